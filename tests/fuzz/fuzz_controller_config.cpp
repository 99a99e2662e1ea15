// controller.yaml (and a scenario's or deploy file's inline controller block).
#include <cstdint>

#include "core/config/controller_config_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hrcscan::fuzz::text_of(data, size);
  hrcscan::fuzz::expect_only_input_error([&] { (void)hrcscan::parse_controller_config(text, "fuzz.yaml"); });
  return 0;
}
