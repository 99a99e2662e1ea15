// A parameters file (load, friction, gains; DESIGN.md), and the JSON/YAML written back from it.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "core/config/parameters_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hrcscan::fuzz::text_of(data, size);
  hrcscan::fuzz::expect_only_input_error([&] {
    const hrcscan::Parameters p = hrcscan::parse_parameters(text, "fuzz.yaml");
    (void)hrcscan::parameters_yaml(p);
    (void)hrcscan::parameters_json(p).dump();
  });
  return 0;
}
