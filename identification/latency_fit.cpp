#include "identification/latency_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hrcscan::identification {

namespace {

void check_series(const JointSeries& s, const char* what) {
  if (static_cast<Eigen::Index>(s.t_s.size()) != s.q.rows())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(s.t_s.size()) + " stamps for " +
                                std::to_string(s.q.rows()) + " rows");
  if (s.t_s.empty()) throw std::invalid_argument(std::string(what) + ": no samples");
}

/// due_k = max(s_k + d, due_(k−1) + t).
std::vector<double> due_times(const std::vector<double>& send_t_s, double period_s, double delay_s) {
  std::vector<double> due(send_t_s.size());
  double last = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < send_t_s.size(); ++k) {
    due[k] = std::max(send_t_s[k] + delay_s, last + period_s);
    last = due[k];
  }
  return due;
}

/// The model arm at τ, given the due times.
void response_at(const JointSeries& commands, const Eigen::RowVectorXd& q_start, const std::vector<double>& due,
                 double period_s, double tau, Eigen::RowVectorXd& out) {
  // First target not yet reached: due_k > τ (the arm is on segment k, or holding before it).
  const auto it = std::upper_bound(due.begin(), due.end(), tau);
  if (it == due.end()) {
    out = commands.q.row(static_cast<Eigen::Index>(due.size() - 1));
    return;
  }
  const auto k = static_cast<Eigen::Index>(it - due.begin());
  const double end = due[static_cast<std::size_t>(k)];
  const double begin = k == 0 ? end - period_s : std::max(due[static_cast<std::size_t>(k - 1)], end - period_s);
  const double s = tau <= begin ? 0.0 : std::clamp((tau - begin) / (end - begin), 0.0, 1.0);
  if (k == 0) {
    out = q_start + (commands.q.row(0) - q_start) * s;
  } else {
    out = commands.q.row(k - 1) + (commands.q.row(k) - commands.q.row(k - 1)) * s;
  }
}

double sum_squares(const JointSeries& commands, const Eigen::RowVectorXd& q_start, const JointSeries& measured,
                   double period_s, double delay_s) {
  const std::vector<double> due = due_times(commands.t_s, period_s, delay_s);
  Eigen::RowVectorXd q(commands.q.cols());
  double sum = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    response_at(commands, q_start, due, period_s, measured.t_s[i], q);
    sum += (measured.q.row(static_cast<Eigen::Index>(i)) - q).squaredNorm();
  }
  return sum;
}

/// The send time at which the monotonic ramp (t, q) commanded `value` (linear between samples).
double send_time_of(const std::vector<double>& t, const std::vector<double>& q, bool rising, double value) {
  const auto below = [rising](double a, double b) { return rising ? a < b : a > b; };
  const auto it = std::lower_bound(q.begin(), q.end(), value, below);
  if (it == q.begin()) return t.front();
  if (it == q.end()) return t.back();
  const auto k = static_cast<std::size_t>(it - q.begin());
  const double f = (value - q[k - 1]) / (q[k] - q[k - 1]);
  return t[k - 1] + f * (t[k] - t[k - 1]);
}

}  // namespace

Eigen::MatrixXd tt_model_response(const JointSeries& commands, const Eigen::RowVectorXd& q_start, double period_s,
                                  double delay_s, const std::vector<double>& at) {
  check_series(commands, "commands");
  if (q_start.size() != commands.q.cols()) throw std::invalid_argument("q_start: wrong number of joints");
  if (!(period_s > 0.0)) throw std::invalid_argument("period_s must be positive");
  const std::vector<double> due = due_times(commands.t_s, period_s, delay_s);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(at.size()), commands.q.cols());
  Eigen::RowVectorXd q(commands.q.cols());
  for (std::size_t i = 0; i < at.size(); ++i) {
    response_at(commands, q_start, due, period_s, at[i], q);
    out.row(static_cast<Eigen::Index>(i)) = q;
  }
  return out;
}

DelayFit fit_tt_delay(const JointSeries& commands, const Eigen::RowVectorXd& q_start, const JointSeries& measured,
                      double period_s, const DelayFitOptions& o) {
  check_series(commands, "commands");
  check_series(measured, "measured");
  if (measured.q.cols() != commands.q.cols() || q_start.size() != commands.q.cols())
    throw std::invalid_argument("commands, q_start and measured must have the same joints");
  if (!(period_s > 0.0) || !(o.grid_step_s > 0.0) || !(o.max_delay_s > o.min_delay_s))
    throw std::invalid_argument("fit_tt_delay: bad period or search range");
  const auto cost = [&](double d) { return sum_squares(commands, q_start, measured, period_s, d); };

  double best_d = o.min_delay_s, best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(std::ceil((o.max_delay_s - o.min_delay_s) / o.grid_step_s));
  for (int i = 0; i <= n; ++i) {
    const double d = std::min(o.max_delay_s, o.min_delay_s + i * o.grid_step_s);
    const double c = cost(d);
    if (c < best) {
      best = c;
      best_d = d;
    }
  }
  // Golden section on the grid cell either side of the best point.
  constexpr double kInvPhi = 0.6180339887498949;
  double a = std::max(o.min_delay_s, best_d - o.grid_step_s), b = std::min(o.max_delay_s, best_d + o.grid_step_s);
  double x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
  double f1 = cost(x1), f2 = cost(x2);
  while (b - a > o.tolerance_s) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kInvPhi * (b - a);
      f1 = cost(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInvPhi * (b - a);
      f2 = cost(x2);
    }
  }
  const double d = 0.5 * (a + b);
  const double c = cost(d);
  if (c < best) {
    best = c;
    best_d = d;
  }

  DelayFit fit;
  fit.delay_s = best_d;
  fit.samples = measured.size();
  fit.residual_rms = std::sqrt(best / static_cast<double>(measured.q.size()));
  return fit;
}

RampLagFit fit_ramp_lag(const std::vector<RampSegment>& segments, double trim) {
  if (!(trim >= 0.0 && trim < 0.5)) throw std::invalid_argument("fit_ramp_lag: trim must be in [0, 0.5)");
  std::vector<double> lags;
  for (std::size_t n = 0; n < segments.size(); ++n) {
    const RampSegment& s = segments[n];
    const std::string name = "ramp segment " + std::to_string(n + 1);
    if (s.command_t_s.size() != s.command_q.size() || s.command_q.size() < 2)
      throw std::invalid_argument(name + ": need >= 2 commanded samples with a time each");
    if (s.measured_t_s.size() != s.measured_q.size())
      throw std::invalid_argument(name + ": measured times and values differ in number");
    const bool rising = s.command_q.back() > s.command_q.front();
    for (std::size_t k = 1; k < s.command_q.size(); ++k) {
      const double dq = s.command_q[k] - s.command_q[k - 1];
      if (!(rising ? dq > 0.0 : dq < 0.0) || !(s.command_t_s[k] > s.command_t_s[k - 1]))
        throw std::invalid_argument(name + ": the commanded ramp is not strictly monotonic in time and value");
    }
    const double lo = std::min(s.command_q.front(), s.command_q.back());
    const double hi = std::max(s.command_q.front(), s.command_q.back());
    const double margin = trim * (hi - lo);
    for (std::size_t i = 0; i < s.measured_q.size(); ++i) {
      const double y = s.measured_q[i];
      if (y <= lo + margin || y >= hi - margin) continue;
      lags.push_back(s.measured_t_s[i] - send_time_of(s.command_t_s, s.command_q, rising, y));
    }
  }
  if (lags.empty()) throw std::invalid_argument("fit_ramp_lag: no measured sample inside a ramp");
  RampLagFit fit;
  fit.samples = lags.size();
  for (const double l : lags) fit.lag_s += l;
  fit.lag_s /= static_cast<double>(lags.size());
  double var = 0.0;
  for (const double l : lags) var += (l - fit.lag_s) * (l - fit.lag_s);
  fit.residual_rms_s = std::sqrt(var / static_cast<double>(lags.size()));
  return fit;
}

}  // namespace hrcscan::identification
