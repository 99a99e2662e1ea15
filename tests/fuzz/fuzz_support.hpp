#pragma once
// What every harness shares: the contract of a loader under bad input. It either
// succeeds or throws InputError (the CLI's one line and exit 2); any other exception
// escaping it is a defect (the CLI would print "error:" and exit 1), so it aborts
// here and libFuzzer keeps the input. Crashes, leaks and UB are caught by the
// sanitizers the harnesses are built with.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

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

/// A stream of datagrams in one input: each [mode][length][length bytes] (the last may be
/// short), handed to `datagram(mode, bytes)` in order. A harness that decodes them from a
/// fresh state carries nothing from one input to the next.
template <class Datagram>
void for_each_datagram(const unsigned char* data, std::size_t size, Datagram&& datagram) {
  std::size_t at = 0;
  while (at + 2 <= size) {
    const unsigned char mode = data[at];
    const std::size_t length = std::min<std::size_t>(data[at + 1], size - at - 2);
    std::vector<unsigned char> bytes(data + at + 2, data + at + 2 + length);
    at += 2 + length;
    datagram(mode, bytes);
  }
}

inline std::string text_of(const unsigned char* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace hrcscan::fuzz
