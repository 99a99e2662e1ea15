// CSV files: the table itself (every cell read as a number), then the calibration
// and friction sample readers of identification/ on the same text.
#include <cstdint>

#include "core/io/csv_table.hpp"
#include "identification/calibration_samples.hpp"
#include "identification/friction_samples.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hrcscan::fuzz::text_of(data, size);
  hrcscan::fuzz::expect_only_input_error([&] {
    const hrcscan::CsvTable table = hrcscan::CsvTable::parse(text, "fuzz.csv");
    for (std::size_t r = 0; r < table.rows(); ++r) {
      (void)table.line(r);
      for (std::size_t c = 0; c < table.header().size(); ++c) {
        hrcscan::fuzz::expect_only_input_error([&] { (void)table.number(r, c); });
      }
    }
    for (const std::string& column : table.header()) {
      if (!table.has(column)) std::abort();
      (void)table.index(column);
    }
  });
  namespace id = hrcscan::identification;
  hrcscan::fuzz::expect_only_input_error([&] { (void)id::parse_calibration_samples(text, "fuzz.csv"); });
  hrcscan::fuzz::expect_only_input_error([&] { (void)id::parse_friction_samples(text, "fuzz.csv"); });
  return 0;
}
