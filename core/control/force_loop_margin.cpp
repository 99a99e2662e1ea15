#include "core/control/force_loop_margin.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/control/latency_schedule.hpp"

namespace hrcscan {
namespace {

using Poly = std::vector<double>;  // coefficients of z^0, z^-1, ...
constexpr double kInf = std::numeric_limits<double>::infinity();

Poly multiply(const Poly& a, const Poly& b) {
  if (a.empty() || b.empty()) return {};
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Poly add(Poly a, const Poly& b, double g = 1.0) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[i] += g * b[i];
  return a;
}

std::complex<double> evaluate(const Poly& p, std::complex<double> z_inv) {
  std::complex<double> v = 0.0;
  for (std::size_t i = p.size(); i-- > 0;) v = v * z_inv + p[i];  // Horner in z^-1
  return v;
}

bool finite(const Poly& p) {
  return std::all_of(p.begin(), p.end(), [](double x) { return std::isfinite(x); });
}

// The segment of the TT playback a time t (s, relative to the tick that reads, at 0) falls in:
// target k (relative tick index, ≤ 0) is due at k·T + L and played linearly over the period
// before; a target not yet sent at t (sent at k·T, after the records of that instant) holds
// the one before. Position and velocity as weights on x_c(k−1), x_c(k).
struct Segment {
  int k = 0;                          ///< the target being moved to
  double w_prev = 0.0, w_next = 0.0;  ///< position weights on x_c(k − 1), x_c(k)
  double v_prev = 0.0, v_next = 0.0;  ///< velocity weights (1/s)
};

Segment segment_at(double t, double latency_s, double period_s) {
  const double u = (t - latency_s) / period_s;
  Segment s;
  // ceil with a tolerance: at a due instant the arm is at that target (s = 1).
  s.k = static_cast<int>(std::ceil(u - 1e-9));
  if (static_cast<double>(s.k) * period_s >= t - 1e-12) {  // not yet sent: hold x_c(k − 1)
    s.w_prev = 1.0;
    return s;
  }
  const double frac = std::clamp(u - static_cast<double>(s.k - 1), 0.0, 1.0);
  s.w_prev = 1.0 - frac;
  s.w_next = frac;
  s.v_prev = -1.0 / period_s;
  s.v_next = 1.0 / period_s;
  return s;
}

void check_model(const ForceLoopModel& m) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("force loop model: " + what); };
  if (!(m.period_s > 0.0) || !std::isfinite(m.period_s)) bad("period_s must be > 0");
  if (!(m.damping_ns_per_m > 0.0) || !std::isfinite(m.damping_ns_per_m)) bad("b must be > 0");
  if (!std::isfinite(m.kp + m.ki + m.kd)) bad("gains must be finite");
  if (!(m.command_latency_s >= 0.0) || m.command_latency_s > 10.0) bad("command latency must be within 0-10 s");
  if (!(m.ft_period_s > 0.0) || m.ft_period_s > m.period_s) bad("ft_period_s must be within (0, period]");
  if (!(m.contact_stiffness_n_per_m > 0.0) || !std::isfinite(m.contact_stiffness_n_per_m)) bad("k must be > 0");
  if (!(m.contact_damping_ns_per_m >= 0.0) || !std::isfinite(m.contact_damping_ns_per_m)) bad("c must be >= 0");
  if (!(m.load_mass_kg >= 0.0) || !std::isfinite(m.load_mass_kg)) bad("load mass must be >= 0");
  if (m.filter.type == FtFilterType::kLowPass && !(m.filter.cutoff_hz > 0.0)) bad("low-pass cut-off must be > 0");
  if (m.filter.type == FtFilterType::kMovingMean && m.filter.window < 1) bad("moving-mean window must be >= 1");
  if (m.extra_ticks < 0 || m.reference_ticks < 1) bad("dead-time ticks: reference >= 1, extra >= 0");
}

}  // namespace

std::complex<double> DiscreteLoop::at_hz(double hz) const {
  const std::complex<double> z_inv = std::polar(1.0, -2.0 * M_PI * hz * period_s);
  return evaluate(num, z_inv) / evaluate(den, z_inv);
}

namespace {
// The closed loop's pole of largest modulus (0 for a constant characteristic polynomial).
std::complex<double> dominant_pole(const DiscreteLoop& loop, double g) {
  Poly c = add(loop.den, loop.num, g);
  while (c.size() > 1 && c.back() == 0.0) c.pop_back();
  if (c.empty() || c.front() == 0.0 || !finite(c))
    throw std::invalid_argument("closed loop: the characteristic polynomial must have a finite, non-zero z^0 term");
  const int n = static_cast<int>(c.size()) - 1;
  if (n == 0) return 0.0;
  // Roots of z^n·Σ c_i z^−i = Σ c_i z^(n−i): the eigenvalues of its companion matrix.
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) companion(0, i) = -c[static_cast<std::size_t>(i + 1)] / c[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  Eigen::Index at = 0;
  solver.eigenvalues().cwiseAbs().maxCoeff(&at);
  return solver.eigenvalues()(at);
}
}  // namespace

double closed_loop_spectral_radius(const DiscreteLoop& loop, double g) { return std::abs(dominant_pole(loop, g)); }

LoopMargins loop_margins(const DiscreteLoop& loop) {
  if (loop.num.empty() || loop.den.empty() || !finite(loop.num) || !finite(loop.den) || !(loop.period_s > 0.0))
    throw std::invalid_argument("loop margins: an empty or non-finite loop");
  constexpr double kStableBelow = 1.0 - 1e-10;
  const auto stable_at = [&](double g) { return closed_loop_spectral_radius(loop, g) < kStableBelow; };
  LoopMargins out;
  const std::complex<double> pole = dominant_pole(loop, 1.0);
  out.spectral_radius = std::abs(pole);
  out.dominant_pole_hz = std::abs(std::arg(pole)) / (2.0 * M_PI * loop.period_s);
  out.stable = out.spectral_radius < kStableBelow;

  // The frequency response on a log grid over (0, Nyquist], ends included.
  const double nyquist_hz = 0.5 / loop.period_s;
  constexpr int kGrid = 6000;
  const double lo_hz = nyquist_hz * 1e-5;
  std::vector<double> hz(kGrid + 1);
  std::vector<std::complex<double>> L(kGrid + 1);
  for (int i = 0; i <= kGrid; ++i) {
    hz[static_cast<std::size_t>(i)] = lo_hz * std::pow(nyquist_hz / lo_hz, static_cast<double>(i) / kGrid);
    L[static_cast<std::size_t>(i)] = loop.at_hz(hz[static_cast<std::size_t>(i)]);
  }
  hz.back() = nyquist_hz;
  L.back() = loop.at_hz(nyquist_hz);
  const auto refine = [&](double a, double b, auto&& f) {  // f(a), f(b) of opposite signs
    double fa = f(a);
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (a + b);
      const double fm = f(mid);
      if ((fm < 0.0) == (fa < 0.0)) {
        a = mid;
        fa = fm;
      } else {
        b = mid;
      }
    }
    return 0.5 * (a + b);
  };

  // Phase crossovers: L real and negative; the gain that puts −1 there is 1/|L|.
  struct Candidate {
    double gain, hz;
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i + 1 < L.size(); ++i) {
    const double a = L[i].imag(), b = L[i + 1].imag();
    if ((a < 0.0) == (b < 0.0) && a != 0.0) continue;
    const double f = a == 0.0 ? hz[i] : refine(hz[i], hz[i + 1], [&](double x) { return loop.at_hz(x).imag(); });
    const std::complex<double> v = loop.at_hz(f);
    if (v.real() < 0.0) candidates.push_back({-1.0 / v.real(), f});
  }
  if (L.back().real() < 0.0) candidates.push_back({-1.0 / L.back().real(), nyquist_hz});

  if (out.stable) {
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.gain < y.gain; });
    out.gain_margin = kInf;
    for (const Candidate& c : candidates)
      if (c.gain > 1.0 && !stable_at(c.gain * (1.0 + 1e-6))) {
        out.gain_margin = c.gain;
        out.phase_crossover_hz = c.hz;
        break;
      }
    for (auto c = candidates.rbegin(); c != candidates.rend(); ++c)  // descending
      if (c->gain < 1.0 && !stable_at(c->gain * (1.0 - 1e-6))) {
        out.lower_gain_margin = c->gain;
        break;
      }
    if (std::isinf(out.gain_margin)) {
      // No confirmed crossing: scan the gain on the roots as a safeguard (a crossing between grid points).
      double g = 1.0;
      while (g < 1e6 && stable_at(g * 1.1)) g *= 1.1;
      if (g < 1e6) {
        double hi = g * 1.1;
        for (int it = 0; it < 60; ++it) (stable_at(std::sqrt(g * hi)) ? g : hi) = std::sqrt(g * hi);
        out.gain_margin = g;
      }
    }
  } else {
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.gain > y.gain; });
    out.gain_margin = 0.0;
    for (const Candidate& c : candidates)
      if (c.gain < 1.0 && stable_at(c.gain * (1.0 - 1e-6))) {
        out.gain_margin = c.gain;
        out.phase_crossover_hz = c.hz;
        break;
      }
    if (out.gain_margin == 0.0) {
      double g = 1.0;
      while (g > 1e-6 && !stable_at(g / 1.1)) g /= 1.1;
      if (g > 1e-6) {
        double lo = g / 1.1;
        for (int it = 0; it < 60; ++it) (stable_at(std::sqrt(g * lo)) ? lo : g) = std::sqrt(g * lo);
        out.gain_margin = lo;
      }
    }
  }

  // Gain crossovers |L| = 1: the phase margin at each, the smallest kept.
  for (std::size_t i = 0; i + 1 < L.size(); ++i) {
    const double a = std::abs(L[i]) - 1.0, b = std::abs(L[i + 1]) - 1.0;
    if ((a < 0.0) == (b < 0.0) && a != 0.0) continue;
    const double f =
        a == 0.0 ? hz[i] : refine(hz[i], hz[i + 1], [&](double x) { return std::abs(loop.at_hz(x)) - 1.0; });
    double pm = 180.0 + std::arg(loop.at_hz(f)) * 180.0 / M_PI;
    if (pm > 180.0) pm -= 360.0;
    if (std::isnan(out.phase_margin_deg) || pm < out.phase_margin_deg) {
      out.phase_margin_deg = pm;
      out.gain_crossover_hz = f;
    }
  }
  if (!std::isnan(out.phase_margin_deg))
    out.delay_margin_s = std::max(0.0, out.phase_margin_deg) * M_PI / 180.0 / (2.0 * M_PI * out.gain_crossover_hz);
  return out;
}

std::vector<double> reading_weights(const ForceLoopModel& m) {
  check_model(m);
  const double T = m.period_s, L = m.command_latency_s;
  const int records = std::max(1, static_cast<int>(std::lround(T / m.ft_period_s)));
  const int size = static_cast<int>(std::ceil(L / T)) + 4;
  std::vector<double> w(static_cast<std::size_t>(size), 0.0);
  const auto put = [&](int k, double value) {  // target x_c(k), k ≤ 0, is z^(k) of the reading tick
    const int lag = -k;
    if (lag < 0 || lag >= size) throw std::logic_error("reading_weights: a target outside the window");
    w[static_cast<std::size_t>(lag)] += value;
  };
  const double k = m.contact_stiffness_n_per_m, c = m.contact_damping_ns_per_m;
  // The tick's reading: the mean of its records, at −T + i·T/records, i = 1..records.
  for (int i = 1; i <= records; ++i) {
    const double t = -T + T * static_cast<double>(i) / records;
    const Segment s = segment_at(t, L, T);
    put(s.k - 1, (k * s.w_prev + c * s.v_prev) / records);
    put(s.k, (k * s.w_next + c * s.v_next) / records);
  }
  // The load's m·a, averaged over the tick: m·(v(0) − v(−T))/T.
  if (m.load_mass_kg > 0.0) {
    const Segment end = segment_at(0.0, L, T), begin = segment_at(-T, L, T);
    put(end.k - 1, m.load_mass_kg * end.v_prev / T);
    put(end.k, m.load_mass_kg * end.v_next / T);
    put(begin.k - 1, -m.load_mass_kg * begin.v_prev / T);
    put(begin.k, -m.load_mass_kg * begin.v_next / T);
  }
  if (w[0] != 0.0) throw std::logic_error("reading_weights: a tick reads its own target");
  return w;
}

DiscreteLoop force_loop(const ForceLoopModel& m) {
  check_model(m);
  const double T = m.period_s, b = m.damping_ns_per_m;
  // The law (Eq. 37 as VariableStiffnessAdmittance::step runs it), Δf → x_c:
  //   ẋ_c(k) = ((k_p + 1)Δf(k) + k_i·T·Σ_{j<k} Δf(j) + k_d·(Δf(k) − Δf(k−1))/T) / b,
  //   x_c(k) = x_c(k−1) + T·ẋ_c(k).
  Poly num_c, den_c;
  if (m.ki != 0.0) {
    num_c = {(m.kp + 1.0) + m.kd / T, -(m.kp + 1.0) + m.ki * T - 2.0 * m.kd / T, m.kd / T};
    den_c = {1.0, -2.0, 1.0};
  } else {  // no integral: the ∫Δf state is not in the loop
    num_c = {(m.kp + 1.0) + m.kd / T, -m.kd / T};
    den_c = {1.0, -1.0};
  }
  for (double& x : num_c) x *= T / b;
  // The F/T filter, stepped once a tick (ft_filter.cpp).
  Poly num_f = {1.0}, den_f = {1.0};
  if (m.filter.type == FtFilterType::kLowPass) {
    const double tau = 1.0 / (2.0 * M_PI * m.filter.cutoff_hz);
    const double alpha = T / (tau + T);
    num_f = {alpha};
    den_f = {1.0, -(1.0 - alpha)};
  } else if (m.filter.type == FtFilterType::kMovingMean) {
    num_f.assign(static_cast<std::size_t>(m.filter.window), 1.0 / m.filter.window);
  }
  // The force Δf is taken on: the reading, plus the dead-time compensation's prediction
  // k̂·F[x_c(k − D_ref) − x_c(k − D)] of what the targets in flight will add.
  Poly q = reading_weights(m);
  if (m.extra_ticks > 0) {
    const int d_ref = m.reference_ticks, d = m.reference_ticks + m.extra_ticks;
    Poly comp(static_cast<std::size_t>(d) + 1, 0.0);
    comp[static_cast<std::size_t>(d_ref)] += m.compensation_stiffness_n_per_m;
    comp[static_cast<std::size_t>(d)] -= m.compensation_stiffness_n_per_m;
    q = add(q, comp);
  }
  DiscreteLoop loop;
  loop.period_s = T;
  loop.num = multiply(multiply(num_c, num_f), q);
  loop.den = multiply(den_c, den_f);
  return loop;
}

ForceLoopModel force_loop_model(const ForceGains& gains, const ControllerConfig& config, double command_latency_s,
                                double ft_period_s, double contact_stiffness_n_per_m, double contact_damping_ns_per_m,
                                double load_mass_kg) {
  if (config.target_base != TargetBase::kPreviousTarget)
    throw std::invalid_argument(
        "force loop model: target_base current_pose closes a loop through the measured pose "
        "(not modelled)");
  // As HybridController's force_loop(): the set for the latency, the part beyond a reference
  // compensated, the rest through the gains' schedule.
  const ForceLatencyPlan plan = force_latency_plan(gains, config.force, command_latency_s, config.period_s);
  const ForceGains run = gains_for_latency(gains, plan.gains_latency_s, config.period_s);
  // The stiffness estimate, held to the estimator's range, taken as the truth.
  const StiffnessEstimationConfig& est = config.force.stiffness_estimation;
  const double k_hat = std::clamp(contact_stiffness_n_per_m, est.min_n_per_m, est.max_n_per_m);
  ForceLoopModel m;
  m.period_s = config.period_s;
  m.kp = run.kp;
  m.ki = run.ki;
  m.kd = run.kd;
  m.damping_ns_per_m = run.damping_ns_per_m;
  if (run.reference_stiffness_n_per_m > 0.0) m.damping_ns_per_m *= k_hat / run.reference_stiffness_n_per_m;
  m.filter = config.ft_filter;
  m.reference_ticks = plan.reference_ticks;
  m.extra_ticks = plan.extra_ticks;
  m.compensation_stiffness_n_per_m = k_hat;
  m.command_latency_s = command_latency_s;
  m.ft_period_s = ft_period_s;
  m.contact_stiffness_n_per_m = contact_stiffness_n_per_m;
  m.contact_damping_ns_per_m = contact_damping_ns_per_m;
  m.load_mass_kg = load_mass_kg;
  return m;
}

WorstMargin worst_force_loop_margin(const ForceGains& gains, const ControllerConfig& config, double command_latency_s,
                                    double ft_period_s, const ValidatedRange& stiffness,
                                    std::span<const double> contact_dampings, double load_mass_kg, int samples) {
  if (!(stiffness.min > 0.0) || !(stiffness.max >= stiffness.min) || samples < 1 || contact_dampings.empty())
    throw std::invalid_argument("worst force loop margin: a stiffness range 0 < min <= max, samples >= 1, a damping");
  WorstMargin worst;
  const int n = stiffness.max > stiffness.min ? std::max(2, samples) : 1;
  for (int i = 0; i < n; ++i) {
    const double k = n == 1 ? stiffness.min
                            : stiffness.min * std::pow(stiffness.max / stiffness.min, static_cast<double>(i) / (n - 1));
    for (const double c : contact_dampings) {
      const LoopMargins lm =
          loop_margins(force_loop(force_loop_model(gains, config, command_latency_s, ft_period_s, k, c, load_mass_kg)));
      ++worst.points;
      if (!std::isnan(lm.phase_margin_deg) &&
          (std::isnan(worst.min_phase_margin_deg) || lm.phase_margin_deg < worst.min_phase_margin_deg))
        worst.min_phase_margin_deg = lm.phase_margin_deg;
      if (worst.points == 1 || lm.gain_margin < worst.margins.gain_margin) {
        worst.margins = lm;
        worst.stiffness_n_per_m = k;
        worst.contact_damping_ns_per_m = c;
      }
    }
  }
  return worst;
}

std::string force_loop_margin_text(const ForceGains& gains, const ControllerConfig& config, double command_latency_s,
                                   double ft_period_s, const ValidatedRange& stiffness,
                                   std::span<const double> contact_dampings, WorstMargin* worst_out) {
  const WorstMargin w =
      worst_force_loop_margin(gains, config, command_latency_s, ft_period_s, stiffness, contact_dampings, 0.0);
  if (worst_out != nullptr) *worst_out = w;
  std::string dampings;
  for (std::size_t i = 0; i < contact_dampings.size(); ++i) {
    char d[32];
    std::snprintf(d, sizeof d, "%s%.4g", i == 0 ? "" : (i + 1 == contact_dampings.size() ? " and " : ", "),
                  contact_dampings[i]);
    dampings += d;
  }
  char gm[32], pm[48] = "", osc[64] = "";
  if (std::isinf(w.margins.gain_margin))
    std::snprintf(gm, sizeof gm, "inf");
  else
    std::snprintf(gm, sizeof gm, "%.3g", w.margins.gain_margin);
  if (!std::isnan(w.min_phase_margin_deg))
    std::snprintf(pm, sizeof pm, " (phase margin %.0f deg)", w.min_phase_margin_deg);
  if (!w.margins.stable)
    std::snprintf(osc, sizeof osc, ", unstable: it rings at %.3g Hz", w.margins.dominant_pole_hz);
  else if (!std::isnan(w.margins.phase_crossover_hz))
    std::snprintf(osc, sizeof osc, ", where it would ring at %.3g Hz", w.margins.phase_crossover_hz);
  char lower[96] = "";
  if (w.margins.lower_gain_margin > 0.0)
    std::snprintf(lower, sizeof lower, "; conditionally stable there: unstable below %.3g of that loop gain",
                  w.margins.lower_gain_margin);
  char text[640];
  std::snprintf(text, sizeof text,
                "gain margin %s%s behind %.4g s over %.4g-%.4g N/m, contact damping %s N*s/m: the worst at %.4g N/m, "
                "%.4g N*s/m%s%s (linearised loop, ideal TT playback, k_e known; core/control/force_loop_margin.hpp)",
                gm, pm, command_latency_s, stiffness.min, stiffness.max, dampings.c_str(), w.stiffness_n_per_m,
                w.contact_damping_ns_per_m, osc, lower);
  return text;
}

}  // namespace hrcscan
