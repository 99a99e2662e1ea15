#pragma once
// A Clock for the collections' tests (latency, speed channel): time stands still until slept,
// so a collection's polls and sends run at exact simulated instants.

#include <algorithm>

#include "core/robot/interfaces.hpp"

namespace hrcscan::identification::testing {

class StepClock final : public Clock {
 public:
  double now() override { return t_; }
  void sleep_until(double t_s) override { t_ = std::max(t_, t_s); }

 private:
  double t_ = 0.0;
};

}  // namespace hrcscan::identification::testing
