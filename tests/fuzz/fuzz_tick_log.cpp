// A tick log read back by `hrcscan replay`.
#include <cmath>
#include <cstdint>

#include "core/log/tick_log.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = hrcscan::fuzz::text_of(data, size);
  hrcscan::fuzz::expect_only_input_error([&] {
    const auto rows = hrcscan::parse_tick_log_inputs(text, "fuzz.csv");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!std::isfinite(rows[i].t) || (i > 0 && !(rows[i].t > rows[i - 1].t))) std::abort();
    }
  });
  return 0;
}
