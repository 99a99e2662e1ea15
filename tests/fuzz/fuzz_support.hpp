#pragma once
// What every harness shares: the contract of a loader under bad input. It either
// succeeds or throws InputError (the CLI's one line and exit 2); any other exception
// escaping it is a defect (the CLI would print "error:" and exit 1), so it aborts
// here and libFuzzer keeps the input. Crashes, leaks and UB are caught by the
// sanitizers the harnesses are built with.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "core/io/input_error.hpp"

namespace hrcscan::fuzz {

template <class F>
void expect_only_input_error(F&& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    const std::string_view what = e.what();
    if (what.empty()) {
      std::fprintf(stderr, "InputError without a message\n");
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped the loader (not an InputError): %s\n", e.what());
    std::abort();
  }
}

inline std::string text_of(const unsigned char* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace hrcscan::fuzz
