// A timing file (`timing:` block, as `hrcscan identify-latency` writes it).
#include <cstdint>

#include "core/config/robot_timing_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hrcscan::fuzz::text_of(data, size);
  hrcscan::fuzz::expect_only_input_error([&] {
    const hrcscan::YamlReader doc = hrcscan::YamlReader::parse(text, "fuzz.yaml");
    const hrcscan::RobotTiming t = hrcscan::read_robot_timing(doc.child("timing"));
    (void)hrcscan::robot_timing_yaml(t);
  });
  return 0;
}
