// hrcscan tune: NLopt over kp, ki, kd, b on simulated scans under a set of
// conditions (command latency, stiffness, start height, seeds) -> gains.yaml with
// the range it was validated for, its stability boundary and a convergence plot.
// With --latency-points, one set tuned at each latency: a latency schedule
// (ForceGains::by_latency), validated at the points and halfway between them.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/config/parameters_file.hpp"
#include "core/config/robot_timing_file.hpp"
#include "core/control/force_loop_margin.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/gain_comparison.hpp"
#include "experiments/plot_script.hpp"
#include "experiments/progress_bar.hpp"
#include "experiments/run_conditions.hpp"
#include "experiments/run_executor.hpp"
#include "experiments/slurm_executor.hpp"
#include "experiments/tuning_cost.hpp"

namespace hrcscan::cli {

class TuneVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--scenarios", scenarios_, "scenario YAMLs to tune on, comma-separated")
        ->required()->delimiter(',')->check(CLI::ExistingFile);
    app.add_option("--seeds", seeds_, "seeds per scenario used for tuning (1..N)")->check(CLI::Range(1, 100));
    app.add_option("--budget", budget_, "evaluations of the cost (global + local)")->check(CLI::Range(8, 100000));
    app.add_option("--out", out_, "gains YAML to write (gains section); also <out>.convergence.csv/.png")->required();
    app.add_option("--duration", duration_,
                   "simulated seconds per run after the expected first contact (default 8; the approach from the "
                   "start height at force.max_approach_speed_m_s comes on top)")
        ->check(CLI::Range(5.0, 3600.0));
    app.add_option("--latency", latency_,
                   "command latency range a,b (s, TT lookahead): runs at a, (a+b)/2 and b (default 0.02,0.12)")
        ->each([this](const std::string&) { latency_given_ = true; });
    app.add_option("--latency-points", latency_points_,
                   "a latency schedule: one gain set tuned at each of these TT lookaheads (s, ascending, "
                   "comma-separated, e.g. 0.02,0.04,0.06,0.12); the robot runs the set for the smallest at or "
                   "above its own, scaled to it (core/control/latency_schedule.hpp)");
    app.add_option("--deploy", deploy_, "tune for the timing of this deploy YAML (its lookahead) instead of --latency")
        ->check(CLI::ExistingFile);
    app.add_option("--timing", timing_, "tune for this timing file (hrcscan identify-latency) instead of --latency")
        ->check(CLI::ExistingFile);
    app.add_option("--stiff", stiff_, "phantom stiffnesses, N/m, comma-separated; 0 = the phantom's own (default 300,0,3000)");
    app.add_option("--heights", heights_, "start heights above the skin, m, comma-separated (default 0.005,0.2)");
    app.add_option("--latency-reference", latency_reference_,
                   "schedule the gains on the robot's command latency, tuned at this one (s; "
                   "core/control/latency_schedule.hpp); default: the upper end of --latency when it is a range; "
                   "0: no latency schedule")
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--schedule-reference", schedule_reference_,
                   "schedule b on the estimated stiffness with this reference (N/m); 0: one fixed b (default 1000); "
                   "with --latency-points one value, or one per point, comma-separated")
        ->delimiter(',');
    app.add_flag("--no-boundary", no_boundary_, "skip the stability-boundary bisection");
    app.add_option("--start", start_, "parameters YAML whose gains start the search (default: the first scenario's)")
        ->check(CLI::ExistingFile);
    app.add_option("--global", global_, "global algorithm: crs2 | direct-l")->check(CLI::IsMember({"crs2", "direct-l"}));
    app.add_option("--local", local_, "local algorithm: cobyla | bobyqa")->check(CLI::IsMember({"cobyla", "bobyqa"}));
    app.add_option("--global-fraction", global_fraction_, "share of the budget for the global phase")
        ->check(CLI::Range(0.1, 0.95));
    app.add_option("--validate-seeds", validate_seeds_, "seeds for the final table (default: 1001..1003, unused)")
        ->delimiter(',');
    app.add_option("-j,--jobs", jobs_, "parallel runs (default: all cores; --executor local)");
    app.add_option("--executor", executor_,
                   "who runs each step's runs: local (this machine's cores) | slurm (one job array per step, "
                   "experiments/slurm_executor.hpp)")
        ->check(CLI::IsMember({"local", "slurm"}));
    app.add_option("--shared", slurm_.shared_dir,
                   "slurm: an existing folder every node sees; the tasks' files go only below it");
    app.add_option("--slurm-partition", slurm_.partition, "slurm: sbatch --partition of the tasks");
    app.add_option("--slurm-time", slurm_.time_limit, "slurm: sbatch --time of a task (e.g. 00:10:00)");
    app.add_option("--slurm-mem", slurm_.memory, "slurm: sbatch --mem of a task (e.g. 1G)");
    app.add_option("--slurm-runs-per-task", slurm_.runs_per_task, "slurm: runs per array task (default 1)")
        ->check(CLI::Range(1, 100000));
    app.add_option("--slurm-task-timeout", slurm_.task_timeout_s,
                   "slurm: s a task may run without its results before it is cancelled and resubmitted (default 600)")
        ->check(CLI::Range(1.0, 1e6));
    app.add_option("--slurm-lost-grace", slurm_.lost_grace_s,
                   "slurm: s a task may be out of the queue without its results before it is resubmitted (default 10)")
        ->check(CLI::Range(0.0, 1e6));
    app.add_option("--slurm-controller-timeout", slurm_.controller_timeout_s,
                   "slurm: s sbatch/squeue may fail before the controller counts as unreachable (default 60)")
        ->check(CLI::Range(0.0, 1e6));
    app.add_option("--slurm-attempts", slurm_.max_attempts, "slurm: submissions per task before giving up (default 3)")
        ->check(CLI::Range(1, 100));
    app.add_option("--slurm-queue-poll", slurm_.queue_poll_s,
                   "slurm: s between two squeue calls at least (default 15: the controller is shared)")
        ->check(CLI::Range(1.0, 3600.0));
    app.add_option("--slurm-submit-timeout", slurm_.submit_timeout_s,
                   "slurm: s one sbatch call may take before the queue is asked whether it queued (default 60)")
        ->check(CLI::Range(1.0, 3600.0));
    app.add_option("--seed", seed_, "NLopt's random seed");
    app.add_flag("--json", json_, "print the gains as JSON on stdout (instead of YAML)");
  }

  int run() override {
    if (executor_ == "local" && !slurm_.shared_dir.empty())
      throw InputError("--shared", "is for --executor slurm");
    // Who runs the runs; checked before anything is run or printed (the shared folder, the controller).
    std::unique_ptr<experiments::RunExecutor> executor;
    experiments::SlurmExecutor* slurm = nullptr;
    if (executor_ == "slurm") {
      // The session folder is named from the command (and the folder it runs in): the same
      // command, e.g. a requeued master job, resumes it (slurm_executor.hpp).
      slurm_.session_key = std::filesystem::current_path().string() + "\n" + command_line();
      auto s = std::make_unique<experiments::SlurmExecutor>(slurm_);
      slurm = s.get();
      executor = std::move(s);
    } else {
      executor = std::make_unique<experiments::LocalExecutor>(jobs_);
    }
    std::vector<experiments::Scenario> scenarios;
    for (const auto& p : scenarios_) scenarios.push_back(experiments::load_scenario(p));
    std::vector<std::uint64_t> seeds;
    for (long i = 1; i <= seeds_; ++i) seeds.push_back(static_cast<std::uint64_t>(i));
    for (const auto s : validate_seeds_)
      if (s >= 1 && s <= seeds_) throw InputError("--validate-seeds", "seed " + std::to_string(s) + " is a tuning seed");

    // The conditions: latency, stiffness, start height.
    experiments::RunConditions conditions;
    std::vector<double> points;  // --latency-points: one gain set tuned at each
    if (!latency_points_.empty()) {
      if (!deploy_.empty() || !timing_.empty() || latency_reference_ >= 0.0 || latency_given_)
        throw InputError("--latency-points", "replaces --latency, --deploy, --timing and --latency-reference");
      points = experiments::parse_number_list(latency_points_, "--latency-points");
      for (std::size_t i = 0; i < points.size(); ++i)
        if (!(points[i] >= 0.01 && points[i] <= 1.0) || (i > 0 && !(points[i] > points[i - 1])))
          throw InputError("--latency-points", "expected ascending TT lookaheads within 0.01-1 s, got '" +
                                                   latency_points_ + "'");
      if (points.size() > static_cast<std::size_t>(ForceGains::kMaxLatencySets) + 1)
        throw InputError("--latency-points", "expected at most " + std::to_string(ForceGains::kMaxLatencySets + 1) +
                                                 " latencies, got " + std::to_string(points.size()));
      conditions.lookahead_s = points;
    } else if (!deploy_.empty() || !timing_.empty()) {
      if (!deploy_.empty() && !timing_.empty()) throw InputError("--deploy/--timing", "give one of them, not both");
      const RobotTiming t = !deploy_.empty() ? load_deploy_timing(deploy_) : load_robot_timing(timing_);
      for (auto& sc : scenarios) sc.world.timing = t;
      conditions.lookahead_s = {t.lookahead_s};
    } else {
      const std::vector<double> range = experiments::parse_number_list(latency_, "--latency");
      if (range.size() != 2 || !(range[0] <= range[1]))
        throw InputError("--latency", "expected a range a,b with a <= b (s), got '" + latency_ + "'");
      conditions.lookahead_s = range[0] == range[1] ? std::vector<double>{range[0]}
                                                    : std::vector<double>{range[0], 0.5 * (range[0] + range[1]), range[1]};
    }
    const std::size_t n_sets = points.empty() ? 1 : points.size();
    std::vector<double> schedule_reference = schedule_reference_;
    if (schedule_reference.empty()) schedule_reference = {1000.0};
    for (const double k : schedule_reference)
      if (!(k >= 0.0 && k <= 1e6)) throw InputError("--schedule-reference", "expected N/m within 0-1e6");
    if (schedule_reference.size() == 1) schedule_reference.resize(n_sets, schedule_reference.front());
    if (schedule_reference.size() != n_sets)
      throw InputError("--schedule-reference", "expected one value, or one per --latency-points latency (" +
                                                   std::to_string(n_sets) + ")");
    conditions.stiffness_n_per_m = experiments::parse_number_list(stiff_, "--stiff");
    conditions.start_height_m = experiments::parse_number_list(heights_, "--heights");
    conditions.duration_after_contact_s = duration_;
    const std::vector<experiments::ConditionedScenario> variants = experiments::expand_conditions(scenarios, conditions);
    double k_lo = 1e300, k_hi = 0.0;
    for (const auto& v : variants) {
      k_lo = std::min(k_lo, v.stiffness_n_per_m);
      k_hi = std::max(k_hi, v.stiffness_n_per_m);
    }
    const double l_lo = conditions.lookahead_s.front(), l_hi = conditions.lookahead_s.back();
    const double range_reference = latency_reference_ >= 0.0 ? latency_reference_ : (l_hi > l_lo ? l_hi : 0.0);

    const ForceGains start = start_.empty() ? scenarios.front().params.gains : load_parameters(start_).gains;
    const double peak_limit_n = 1.5 * std::abs(scenarios.front().controller.force.desired_force_n);
    std::cerr << "tuning " << n_sets << " gain set(s) on " << variants.size() / n_sets << " variant(s) ("
              << scenarios.size() << " scenario(s) x " << conditions.stiffness_n_per_m.size() << " stiffness x "
              << conditions.start_height_m.size() << " start height x "
              << (points.empty() ? conditions.lookahead_s.size() : 1) << " latency) x " << seeds.size()
              << " seed(s), budget " << budget_ << " evaluations each, first-contact peak <= " << peak_limit_n
              << " N\n";

    // One tuned set: over `own` (the variants at its latencies), for `latency_reference`.
    struct TunedSet {
      identification::GainTuningResult result;
      double boundary = std::nan("");
      double latency_lo = 0.0;  ///< the lowest latency it was tuned at
    };
    const auto tune_set = [&](const std::vector<experiments::ConditionedScenario>& own, double latency_lo,
                              double latency_reference, double stiffness_reference, const std::string& label) {
      identification::GainTuningOptions options;
      options.budget = budget_;
      options.global_fraction = global_fraction_;
      options.global = global_ == "crs2" ? identification::GlobalAlgorithm::kCrs2 : identification::GlobalAlgorithm::kDirectL;
      options.local = local_ == "cobyla" ? identification::LocalAlgorithm::kCobyla : identification::LocalAlgorithm::kBobyqa;
      // b up to 4000 N·s/m: behind 120 ms the contact loop gain k_e·(k_p + 1)/b must stay
      // near 2 s⁻¹, i.e. b ≈ 500·(k_p + 1) N·s/m per 1000 N/m (DESIGN.md). With b scheduled on
      // the stiffness the box is the band of loop gains 0.25–10 s⁻¹ at the reference, and
      // k_d small (a derivative at the 25 Hz Nyquist rate only rings through the probe's m·a).
      options.bounds.hi.damping_ns_per_m = 4000.0;
      if (stiffness_reference > 0.0) {
        options.bounds.lo = ForceGains{{0.0, 0.5, 0.0, 100.0}};
        options.bounds.hi = ForceGains{{3.0, 20.0, 0.05, 4000.0}};
      }
      options.seed = seed_;
      options.start = start;
      options.peak_limit_n = peak_limit_n;
      experiments::ProgressBar bar(budget_, "evals");
      const auto cost = [&](ForceGains g) {
        g.reference_stiffness_n_per_m = stiffness_reference;
        g.reference_latency_s = latency_reference;
        return experiments::evaluate_gains(g, own, seeds, *executor);
      };
      TunedSet t;
      t.result = identification::tune_gains(cost, options, [&](const identification::TuningStep& s) {
        char note[128];
        // Until a set meets the first-contact peak limit there is no best cost to show.
        if (std::isnan(s.best))
          std::snprintf(note, sizeof note, "%snone within the %.1f N peak yet (%s)", label.c_str(), options.peak_limit_n,
                        s.phase.c_str());
        else
          std::snprintf(note, sizeof note, "%sbest cost %.4f (%s)", label.c_str(), s.best, s.phase.c_str());
        bar.update(s.index, note);
      });
      bar.finish();
      if (!t.result.feasible) std::cerr << "warning: " << label << "no evaluated gain set met the peak-force constraint\n";
      t.result.best.reference_stiffness_n_per_m = stiffness_reference;
      t.result.best.reference_latency_s = latency_reference;
      t.latency_lo = latency_lo;
      // The stability boundary: the largest lookahead at which the tuned gains stay
      // stable on the stiffest variants, from the short start, with the operator's hand
      // still — under the stroke the surface's own disturbance (the chest's ribs) leaves more
      // than the criterion's 1 N RMS behind a long latency whether or not the loop is stable.
      if (!no_boundary_) {
        std::vector<experiments::ConditionedScenario> stiffest;
        for (const auto& v : own)
          if (v.stiffness_n_per_m >= k_hi && v.lookahead_s == t.latency_lo &&
              v.scenario.world.start_height_m == conditions.start_height_m.front()) {
            stiffest.push_back(v);
            stiffest.back().scenario.world.stroke_start_s = 1e9;
          }
        std::cerr << label << "stability boundary: bisecting the lookahead on " << stiffest.size()
                  << " stiffest variant(s)...\n";
        t.boundary = experiments::stability_boundary(t.result.best, stiffest, {seeds.front()}, t.latency_lo, 1.0, 6,
                                                     *executor);
        std::cerr << label << "stability boundary: stable up to a lookahead of " << t.boundary << " s at " << k_hi
                  << " N/m\n";
      }
      return t;
    };

    std::vector<TunedSet> sets;
    if (points.empty()) {
      sets.push_back(tune_set(variants, l_lo, range_reference, schedule_reference.front(), ""));
    } else {
      for (std::size_t i = 0; i < points.size(); ++i) {
        std::vector<experiments::ConditionedScenario> own;
        for (const auto& v : variants)
          if (v.lookahead_s == points[i]) own.push_back(v);
        char label[64];
        std::snprintf(label, sizeof label, "set %zu/%zu (%.0f ms): ", i + 1, points.size(), points[i] * 1000);
        sets.push_back(tune_set(own, points[i], points[i], schedule_reference[i], label));
      }
    }
    // The schedule: the first set, and each further one for its latency.
    ForceGains tuned = sets.front().result.best;
    for (std::size_t i = 1; i < sets.size(); ++i)
      tuned.by_latency[static_cast<std::size_t>(tuned.by_latency_count++)] = sets[i].result.best;

    // The paper's gains and the tuned gains side by side on seeds not used for tuning and on
    // stiff variants; with --latency-points also halfway between the points (whole ms), where
    // the set above is sped up to the robot's latency.
    std::vector<std::uint64_t> vseeds(validate_seeds_.begin(), validate_seeds_.end());
    if (vseeds.empty()) vseeds = {1001, 1002, 1003};
    experiments::RunConditions validation = conditions;
    if (!points.empty()) {
      validation.lookahead_s.clear();
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (i > 0) validation.lookahead_s.push_back(std::round(500.0 * (points[i - 1] + points[i])) / 1000.0);
        validation.lookahead_s.push_back(points[i]);
      }
      validation.lookahead_s.erase(std::unique(validation.lookahead_s.begin(), validation.lookahead_s.end()),
                                   validation.lookahead_s.end());
    }
    std::cerr << "validating on " << vseeds.size() << " unused seed(s) at " << validation.lookahead_s.size()
              << " latency(ies)...\n";
    const std::vector<experiments::NamedGains> named = {{"paper", ForceGains{}}, {"tuned", tuned}};
    const auto rows = experiments::compare_gains(named, scenarios, vseeds, validation, *executor);
    // Validated for the latencies from the first up to the one before the first where a
    // validation run stopped (none, if that is the first): what `deploy` then accepts.
    const std::size_t L = validation.lookahead_s.size();
    std::size_t clean = L;  // latencies without a stop, from the first
    std::string stopped_at;
    for (std::size_t l = 0; l < L && stopped_at.empty(); ++l)
      for (const auto& row : rows)
        if (row.per_run[L + l].safety_stops > 0) {
          clean = l;
          char b[96];
          std::snprintf(b, sizeof b, "%.0f ms (%s, seed %llu)", validation.lookahead_s[l] * 1000, row.scenario.c_str(),
                        static_cast<unsigned long long>(row.seed));
          stopped_at = b;
          break;
        }
    if (!stopped_at.empty())
      std::cerr << "warning: a validation run stopped at " << stopped_at << ": "
                << (clean > 0 ? "validated only up to " + format_double(validation.lookahead_s[clean - 1]) + " s"
                              : std::string("validated for no latency"))
                << "\n";

    std::string header;
    char line[512];
    const identification::GainTuningResult& first = sets.front().result;
    std::snprintf(line, sizeof line,
                  "# Tuned by `hrcscan tune` (NLopt %s then %s, %d evaluations per set) on %zu variant(s) x %zu "
                  "seed(s):\n# latency %.3g-%.3g s%s, stiffness %.0f-%.0f N/m, start heights %s m%s.\n",
                  global_.c_str(), local_.c_str(), first.evaluations, variants.size() / n_sets, seeds.size(), l_lo,
                  l_hi, points.empty() ? "" : " (one set tuned at each)", k_lo, k_hi, heights_.c_str(),
                  schedule_reference.front() > 0.0 ? ", b scheduled on the estimated stiffness" : "");
    header += line;
    for (const TunedSet& t : sets) {
      const std::string at = points.empty() ? "" : "At " + std::to_string(std::lround(t.latency_lo * 1000)) + " ms: c";
      std::snprintf(line, sizeof line,
                    "# %sost (max + mean over runs of RMS error + overshoot and settling penalties) %.6g, "
                    "first-contact peak %.3f N.\n",
                    at.empty() ? "C" : at.c_str(), t.result.best_value.cost, t.result.best_value.peak_force_n);
      header += line;
      if (no_boundary_)
        std::snprintf(line, sizeof line, "# Stability boundary: not computed (--no-boundary).\n");
      else
        std::snprintf(line, sizeof line,
                      "# Stability boundary: stable up to a lookahead of %.3f s at %.0f N/m (the hand still).\n",
                      t.boundary, k_hi);
      header += line;
      // The computed stability margin at the set's latency over the tuned stiffness range, on
      // undamped contact and the phantoms' own damping (core/control/force_loop_margin.hpp).
      std::vector<double> dampings = {0.0};
      for (const auto& sc : scenarios)
        if (std::find(dampings.begin(), dampings.end(), sc.world.phantom.damping_ns_per_m) == dampings.end())
          dampings.push_back(sc.world.phantom.damping_ns_per_m);
      header += "# Computed: " +
                force_loop_margin_text(t.result.best, scenarios.front().controller, t.latency_lo,
                                       scenarios.front().world.timing.ft_period_s, {std::max(k_lo, 1.0), k_hi},
                                       dampings) +
                ".\n";
    }
    header += "# Validation on seeds not used for tuning (targets met of " + std::to_string(rows.size()) + " runs):";
    for (std::size_t l = 0; l < L; ++l) {
      int met = 0;
      for (const auto& row : rows) met += row.meets[L + l] ? 1 : 0;
      std::snprintf(line, sizeof line, "%s %d @%ld ms", l ? "," : "", met, std::lround(validation.lookahead_s[l] * 1000));
      header += line;
    }
    header += ".\n";
    if (!stopped_at.empty()) header += "# A validation run stopped at " + stopped_at + ".\n";

    Parameters p;
    p.gains = tuned;
    if (clean > 0) p.gains_validated.latency_s = ValidatedRange{l_lo, validation.lookahead_s[clean - 1]};
    p.gains_validated.stiffness_n_per_m = ValidatedRange{k_lo, k_hi};
    write_file_atomically(out_, header + parameters_yaml(p, false, false, true));
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const std::string stem =
          points.empty() ? out_ : out_ + "." + std::to_string(std::lround(points[i] * 1000)) + "ms";
      const std::string csv = stem + ".convergence.csv", png = stem + ".convergence.png";
      write_file_atomically(csv, identification::tuning_history_csv(sets[i].result.history));
      std::string error;
      if (experiments::run_plot_script("plot_convergence.py", {csv, png}, error))
        std::cerr << "convergence plot: " << png << "\n";
      else
        std::cerr << "convergence plot not drawn: " << error << "\n";
    }
    if (json_)
      std::cout << parameters_json(p, false, false, true).dump(2) << "\n" << std::flush;
    else
      std::cout << parameters_yaml(p, false, false, true) << std::flush;
    std::cout << "\n" << experiments::gain_comparison_table(named, rows) << std::flush;
    if (slurm != nullptr) {
      const auto& st = slurm->stats();
      std::fprintf(stderr,
                   "slurm: %ld steps, %ld array tasks (%ld resubmitted, %ld adopted), %ld runs resumed, %ld squeue "
                   "calls; %.1f s in steps, %.1f s of it simulating (summed over tasks): %.2f s per step\n",
                   st.steps, st.tasks, st.resubmitted, st.adopted, st.resumed_runs, st.queue_polls, st.wall_s, st.run_s,
                   st.steps > 0 ? st.wall_s / static_cast<double>(st.steps) : 0.0);
    }
    return 0;
  }

 private:
  /// This process's arguments, NUL-separated (/proc/self/cmdline).
  static std::string command_line() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  std::vector<std::string> scenarios_;
  long seeds_ = 1;
  int budget_ = 120;
  std::string out_;
  double duration_ = 8.0;
  std::string latency_ = "0.02,0.12", deploy_, timing_, stiff_ = "300,0,3000", heights_ = "0.005,0.2";
  std::string latency_points_;
  bool latency_given_ = false;
  std::vector<double> schedule_reference_;  ///< empty: 1000 N/m
  double latency_reference_ = -1.0;  ///< < 0: the default (see --latency-reference)
  bool no_boundary_ = false;
  std::string start_;
  std::string global_ = "crs2", local_ = "cobyla";
  double global_fraction_ = 0.6;
  std::vector<long> validate_seeds_;
  int jobs_ = 0;
  std::string executor_ = "local";
  experiments::SlurmOptions slurm_;
  std::uint64_t seed_ = 1;
  bool json_ = false;
};

HRCSCAN_REGISTER_VERB(TuneVerb, "tune", "Tune the force gains (kp, ki, kd, b) on simulated scans with NLopt")

}  // namespace hrcscan::cli
