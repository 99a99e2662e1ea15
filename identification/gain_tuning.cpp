#include "identification/gain_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

namespace hrcscan::identification {
namespace {

double lerp_log(double lo, double hi, double u) { return std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))); }
double unlerp_log(double lo, double hi, double v) {
  return (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo));
}
double unlerp(double lo, double hi, double v) { return hi > lo ? (v - lo) / (hi - lo) : 0.0; }

void check_bounds(const GainBounds& b) {
  const bool ok = b.lo.kp >= 0 && b.hi.kp >= b.lo.kp && b.lo.ki > 0 && b.hi.ki >= b.lo.ki && b.lo.kd >= 0 &&
                  b.hi.kd >= b.lo.kd && b.lo.damping_ns_per_m > 0 && b.hi.damping_ns_per_m >= b.lo.damping_ns_per_m;
  if (!ok) throw std::invalid_argument("gain bounds: need 0 <= lo <= hi (ki, b: 0 < lo)");
}

/// Evaluates through the cost callback, keeps the history and the best point.
class Tracker {
 public:
  Tracker(const GainCost& cost, const GainTuningOptions& o, const std::function<void(const TuningStep&)>& progress)
      : cost_(cost), options_(o), progress_(progress) {}

  /// Penalised cost at x (cached: COBYLA asks for objective and constraint at the same x).
  const TuningStep& at(const std::vector<double>& x, const char* phase) {
    if (!history_.empty() && x == last_x_) return history_.back();
    if (count() >= options_.budget) throw nlopt::forced_stop();
    TuningStep step;
    step.index = count() + 1;
    step.phase = phase;
    step.gains = from_unit(x, options_.bounds);
    step.value = cost_(step.gains);
    if (!std::isfinite(step.value.cost)) step.value.cost = kInfeasiblePenalty;
    const double excess = std::max(step.value.peak_force_n - options_.peak_limit_n, 0.0) + step.value.shortfall;
    const bool feasible = step.value.peak_force_n <= options_.peak_limit_n && !(step.value.shortfall > 0.0);
    step.penalised = step.value.cost + (feasible ? 0.0 : kInfeasiblePenalty + excess);
    if (feasible && (!have_best_ || step.penalised < best_.penalised)) {
      best_ = step;
      best_x_ = x;
      have_best_ = true;
    }
    if (!have_best_ && (!have_any_ || step.penalised < least_.penalised)) {
      least_ = step;
      least_x_ = x;
      have_any_ = true;
    }
    step.best = have_best_ ? best_.penalised : std::numeric_limits<double>::quiet_NaN();
    history_.push_back(step);
    last_x_ = x;
    if (progress_) progress_(history_.back());
    return history_.back();
  }
  int count() const { return static_cast<int>(history_.size()); }
  bool have_best() const { return have_best_; }
  const TuningStep& best() const { return have_best_ ? best_ : least_; }
  const std::vector<double>& best_x() const { return have_best_ ? best_x_ : least_x_; }
  std::vector<TuningStep>& history() { return history_; }

 private:
  const GainCost& cost_;
  const GainTuningOptions& options_;
  const std::function<void(const TuningStep&)>& progress_;
  std::vector<TuningStep> history_;
  std::vector<double> last_x_;
  TuningStep best_, least_;
  std::vector<double> best_x_, least_x_;
  bool have_best_ = false, have_any_ = false;
};

struct PhaseData {
  Tracker* tracker;
  const char* phase;
  const GainTuningOptions* options;
};

double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* d = static_cast<PhaseData*>(data);
  if (!grad.empty()) throw std::invalid_argument("derivative-free algorithms only");
  const TuningStep& s = d->tracker->at(x, d->phase);
  // COBYLA handles the constraint itself: give it the plain cost.
  return std::string(d->phase) == "local" && d->options->local == LocalAlgorithm::kCobyla ? s.value.cost : s.penalised;
}

double peak_constraint(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* d = static_cast<PhaseData*>(data);
  if (!grad.empty()) throw std::invalid_argument("derivative-free algorithms only");
  return d->tracker->at(x, d->phase).value.peak_force_n - d->options->peak_limit_n;  // <= 0
}

double shortfall_constraint(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* d = static_cast<PhaseData*>(data);
  if (!grad.empty()) throw std::invalid_argument("derivative-free algorithms only");
  return d->tracker->at(x, d->phase).value.shortfall;  // <= 0
}

void run_phase(nlopt::opt& opt, std::vector<double>& x) {
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    // the budget is spent
  } catch (const nlopt::roundoff_limited&) {
    // converged as far as floating point allows
  }
}

}  // namespace

std::vector<double> to_unit(const ForceGains& g, const GainBounds& b) {
  std::vector<double> x = {unlerp(b.lo.kp, b.hi.kp, g.kp), unlerp_log(b.lo.ki, b.hi.ki, g.ki),
                           unlerp(b.lo.kd, b.hi.kd, g.kd),
                           unlerp_log(b.lo.damping_ns_per_m, b.hi.damping_ns_per_m, g.damping_ns_per_m)};
  for (double& v : x) v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
  return x;
}

ForceGains from_unit(const std::vector<double>& x, const GainBounds& b) {
  ForceGains g;
  g.kp = b.lo.kp + x[0] * (b.hi.kp - b.lo.kp);
  g.ki = b.hi.ki > b.lo.ki ? lerp_log(b.lo.ki, b.hi.ki, x[1]) : b.lo.ki;
  g.kd = b.lo.kd + x[2] * (b.hi.kd - b.lo.kd);
  g.damping_ns_per_m = b.hi.damping_ns_per_m > b.lo.damping_ns_per_m
                           ? lerp_log(b.lo.damping_ns_per_m, b.hi.damping_ns_per_m, x[3])
                           : b.lo.damping_ns_per_m;
  return g;
}

GainTuningResult tune_gains(const GainCost& cost, const GainTuningOptions& options,
                            const std::function<void(const TuningStep&)>& progress) {
  check_bounds(options.bounds);
  if (options.budget < 8) throw std::invalid_argument("gain tuning: budget must be at least 8 evaluations");
  const unsigned n = 4;
  Tracker tracker(cost, options, progress);
  const std::vector<double> lo(n, 0.0), hi(n, 1.0);

  // Global phase.
  const int global_budget =
      std::clamp(static_cast<int>(std::lround(options.global_fraction * options.budget)), 1, options.budget - 1);
  nlopt::srand(static_cast<unsigned long>(options.seed));
  nlopt::opt global(options.global == GlobalAlgorithm::kCrs2 ? nlopt::GN_CRS2_LM : nlopt::GN_DIRECT_L, n);
  global.set_lower_bounds(lo);
  global.set_upper_bounds(hi);
  global.set_maxeval(global_budget);
  if (options.global == GlobalAlgorithm::kCrs2)
    global.set_population(std::max(10u, std::min(5u * (n + 1), static_cast<unsigned>(global_budget / 2))));
  PhaseData gdata{&tracker, "global", &options};
  global.set_min_objective(objective, &gdata);
  std::vector<double> x = to_unit(options.start, options.bounds);
  run_phase(global, x);

  // Local phase from the best point so far (feasible if any).
  const int remaining = options.budget - tracker.count();
  if (remaining > 0) {
    std::vector<double> x0 = tracker.count() > 0 ? tracker.best_x() : to_unit(options.start, options.bounds);
    nlopt::opt local(options.local == LocalAlgorithm::kCobyla ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA, n);
    local.set_lower_bounds(lo);
    local.set_upper_bounds(hi);
    local.set_maxeval(remaining + 1);  // +1: the cached re-evaluation of x0
    local.set_xtol_abs(1e-4);
    local.set_initial_step(0.08);
    PhaseData ldata{&tracker, "local", &options};
    local.set_min_objective(objective, &ldata);
    if (options.local == LocalAlgorithm::kCobyla) {
      local.add_inequality_constraint(peak_constraint, &ldata, 1e-6);
      local.add_inequality_constraint(shortfall_constraint, &ldata, 1e-9);
    }
    run_phase(local, x0);
  }

  GainTuningResult result;
  result.best = tracker.best().gains;
  result.best_value = tracker.best().value;
  result.feasible = tracker.have_best();
  result.evaluations = tracker.count();
  result.history = std::move(tracker.history());
  return result;
}

std::string tuning_history_csv(const std::vector<TuningStep>& history) {
  std::ostringstream out;
  out.precision(17);
  out << "index,phase,kp,ki,kd,b,cost,peak_force_n,shortfall,penalised,best\n";
  for (const auto& s : history)
    out << s.index << "," << s.phase << "," << s.gains.kp << "," << s.gains.ki << "," << s.gains.kd << ","
        << s.gains.damping_ns_per_m << "," << s.value.cost << "," << s.value.peak_force_n << "," << s.value.shortfall
        << "," << s.penalised << "," << s.best << "\n";
  return out.str();
}

}  // namespace hrcscan::identification
