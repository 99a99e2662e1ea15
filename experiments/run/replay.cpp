#include "experiments/run/replay.hpp"

#include <cmath>

#include "core/control/hybrid_controller.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv_table.hpp"
#include "core/log/tick_log.hpp"

namespace hrcscan {

double replay_dt(double t_prev, double t, double period_s) {
  const double gap = t - t_prev;
  if (!(period_s > 0.0)) return gap;
  const double periods = std::round(gap / period_s);
  return periods >= 1.0 && std::abs(gap / period_s - periods) <= 0.25 ? periods * period_s : gap;
}

std::vector<ControllerOutput> replay(const std::vector<ControllerInput>& inputs, const ControllerConfig& config,
                                     const Parameters& params, const std::vector<bool>& unplayed) {
  HybridController controller(config, params);
  std::vector<ControllerOutput> outputs;
  outputs.reserve(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const double dt = i == 0 ? config.period_s : replay_dt(inputs[i - 1].t, inputs[i].t, config.period_s);
    outputs.push_back(controller.step(inputs[i], dt));
    if (i < unplayed.size() && unplayed[i]) controller.continue_from(inputs[i].tcp_RB);
  }
  return outputs;
}

std::size_t replay_file(const std::filesystem::path& input, const std::filesystem::path& output,
                        const ControllerConfig& config, const Parameters& params) {
  const CsvTable table = CsvTable::read(input);
  const std::vector<ControllerInput> inputs = tick_log_inputs(table);
  std::vector<bool> unplayed;
  if (table.has("tick_unplayed"))
    for (std::size_t r = 0; r < table.rows(); ++r) unplayed.push_back(table.number(r, "tick_unplayed") != 0.0);
  const std::vector<ControllerOutput> outputs = replay(inputs, config, params, unplayed);
  AtomicFile file(output);
  TickLogWriter writer(file.stream());
  for (std::size_t i = 0; i < inputs.size(); ++i) writer.write(inputs[i], outputs[i]);
  file.commit();
  return inputs.size();
}

}  // namespace hrcscan
