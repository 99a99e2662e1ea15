// deploy.yaml, resolved against data/deploy/ (so its relative controller, params and
// timing files are the shipped ones), and the timing read from the same document.
#include <cstdint>
#include <filesystem>

#include "core/config/robot_timing_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/deploy/deploy_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hrcscan::fuzz::text_of(data, size);
  const std::filesystem::path base = std::filesystem::path(HRCSCAN_DATA_DIR) / "deploy";
  hrcscan::fuzz::expect_only_input_error([&] { (void)hrcscan::deploy::parse_deploy_config(text, "fuzz.yaml", base); });
  hrcscan::fuzz::expect_only_input_error(
      [&] { (void)hrcscan::read_deploy_timing(hrcscan::YamlReader::parse(text, "fuzz.yaml"), base); });
  return 0;
}
