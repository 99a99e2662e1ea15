// hrcscan tune: NLopt over kp, ki, kd, b on simulated scans under a set of
// conditions (command latency, stiffness, start height, seeds) -> gains.yaml with
// the range it was validated for, its stability boundary and a convergence plot.
// With --latency-points, one set tuned at each latency: a latency schedule
// (ForceGains::by_latency), validated at the points and halfway between them.
// The study is experiments/study/tune_study.hpp; this verb parses the flags, picks the
// executor (local or Slurm), shows the progress and writes the files.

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
#include "core/io/csv_table.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/common_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/study/gain_comparison.hpp"
#include "experiments/report/plot_script.hpp"
#include "experiments/report/progress_bar.hpp"
#include "experiments/study/run_conditions.hpp"
#include "experiments/exec/run_executor.hpp"
#include "experiments/exec/slurm_executor.hpp"
#include "experiments/study/tune_study.hpp"

namespace hrcscan::cli {

class TuneVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--scenarios", scenarios_, "scenario YAMLs to tune on, comma-separated")
        ->required()
        ->delimiter(',')
        ->check(CLI::ExistingFile);
    app.add_option("--seeds", seeds_, "seeds per scenario used for tuning (1..N)")->check(CLI::Range(1, 100));
    app.add_option("--budget", budget_, "evaluations of the cost (global + local)")->check(CLI::Range(8, 100000));
    app.add_option("--out", out_, "gains YAML to write (gains section); also <out>.convergence.csv/.png")->required();
    app.add_option("--duration", duration_,
                   "simulated seconds per run after the expected first contact (default 8; the approach from the "
                   "start height at the approach speed comes on top: force.max_approach_speed_m_s, no faster than "
                   "force.touch_stiffness_n_per_m allows)")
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
    app.add_option("--stiff", stiff_,
                   "phantom stiffnesses, N/m, comma-separated; 0 = the phantom's own (default 300,0,3000)");
    app.add_option("--heights", heights_, "start heights above the skin, m, comma-separated (default 0.005,0.2)");
    conditions_.add_to(app, "--timing or the scenarios' timing");
    app.add_option("--min-gain-margin", min_gain_margin_,
                   "a constraint of the search: each set's computed gain margin on the linearised force loop at its "
                   "latency over the stiffness range, undamped and with the phantoms' damping "
                   "(core/control/force_loop_margin.hpp), at least this (e.g. 2; default 0: none)")
        ->check(CLI::Range(0.0, 100.0));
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
    app.add_option("--global", global_, "global algorithm: crs2 | direct-l")
        ->check(CLI::IsMember({"crs2", "direct-l"}));
    app.add_option("--local", local_, "local algorithm: cobyla | bobyqa")->check(CLI::IsMember({"cobyla", "bobyqa"}));
    app.add_option("--global-fraction", global_fraction_, "share of the budget for the global phase")
        ->check(CLI::Range(0.1, 0.95));
    app.add_option("--validate-seeds", validate_seeds_, "seeds for the final table (default: 1001..1003, unused)")
        ->delimiter(',');
    app.add_option("-j,--jobs", jobs_, "parallel runs (default: all cores; --executor local)");
    app.add_option("--executor", executor_,
                   "who runs each step's runs: local (this machine's cores) | slurm (one job array per step, "
                   "experiments/exec/slurm_executor.hpp)")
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
    if (executor_ == "local" && !slurm_.shared_dir.empty()) throw InputError("--shared", "is for --executor slurm");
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
      if (s >= 1 && s <= seeds_)
        throw InputError("--validate-seeds", "seed " + std::to_string(s) + " is a tuning seed");

    // The conditions: latency, stiffness, start height.
    experiments::RunConditions conditions;
    std::vector<double> points;  // --latency-points: one gain set tuned at each
    if (!latency_points_.empty()) {
      if (!deploy_.empty() || latency_reference_ >= 0.0 || latency_given_)
        throw InputError("--latency-points", "replaces --latency, --deploy and --latency-reference");
      if (!timing_.empty()) {
        // The robot's identified timing, its latency replaced by the points.
        const RobotTiming t = load_robot_timing(timing_);
        for (auto& sc : scenarios) sc.world.timing = t;
      }
      points = experiments::parse_number_list(latency_points_, "--latency-points");
      const bool speed =
          conditions_.channel == "speed" || (conditions_.channel.empty() && !timing_.empty() &&
                                             scenarios.front().world.timing.command_channel == CommandChannel::kSpeed);
      const double lowest = speed ? 0.0 : 0.01;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (!(points[i] >= lowest && points[i] <= 1.0) || (i > 0 && !(points[i] > points[i - 1])))
          throw InputError("--latency-points",
                           std::string("expected ascending ") +
                               (speed ? "speed-channel delays within 0-1 s" : "TT lookaheads within 0.01-1 s") +
                               ", got '" + latency_points_ + "'");
      if (points.size() > static_cast<std::size_t>(ForceGains::kMaxLatencySets) + 1)
        throw InputError("--latency-points", "expected at most " + std::to_string(ForceGains::kMaxLatencySets + 1) +
                                                 " latencies, got " + std::to_string(points.size()));
      conditions.lookahead_s = points;
    } else if (!deploy_.empty() || !timing_.empty()) {
      if (!deploy_.empty() && !timing_.empty()) throw InputError("--deploy/--timing", "give one of them, not both");
      const RobotTiming t = !deploy_.empty() ? load_deploy_timing(deploy_) : load_robot_timing(timing_);
      for (auto& sc : scenarios) sc.world.timing = t;
      conditions.lookahead_s = {t.channel_latency_s()};
    } else {
      const std::vector<double> range = experiments::parse_number_list(latency_, "--latency");
      if (range.size() != 2 || !(range[0] <= range[1]))
        throw InputError("--latency", "expected a range a,b with a <= b (s), got '" + latency_ + "'");
      conditions.lookahead_s = range[0] == range[1]
                                   ? std::vector<double>{range[0]}
                                   : std::vector<double>{range[0], 0.5 * (range[0] + range[1]), range[1]};
    }
    const std::size_t n_sets = points.empty() ? 1 : points.size();
    std::vector<double> schedule_reference = schedule_reference_;
    if (schedule_reference.empty()) schedule_reference = {1000.0};
    for (const double k : schedule_reference)
      if (!(k >= 0.0 && k <= 1e6)) throw InputError("--schedule-reference", "expected N/m within 0-1e6");
    if (schedule_reference.size() == 1) schedule_reference.resize(n_sets, schedule_reference.front());
    if (schedule_reference.size() != n_sets)
      throw InputError("--schedule-reference",
                       "expected one value, or one per --latency-points latency (" + std::to_string(n_sets) + ")");
    conditions.stiffness_n_per_m = experiments::parse_number_list(stiff_, "--stiff");
    conditions.start_height_m = experiments::parse_number_list(heights_, "--heights");
    conditions_.apply(conditions);
    conditions.duration_after_contact_s = duration_;
    const double l_lo = conditions.lookahead_s.front(), l_hi = conditions.lookahead_s.back();

    experiments::TuneStudyOptions study;
    study.scenarios = scenarios;
    study.seeds = seeds;
    if (!validate_seeds_.empty()) study.validate_seeds.assign(validate_seeds_.begin(), validate_seeds_.end());
    study.conditions = conditions;
    study.latency_points = points;
    study.latency_reference = latency_reference_ >= 0.0 ? latency_reference_ : (l_hi > l_lo ? l_hi : 0.0);
    study.schedule_reference = schedule_reference;
    study.boundary = !no_boundary_;
    study.min_gain_margin = min_gain_margin_;
    study.start = start_.empty() ? scenarios.front().params.gains : load_parameters(start_).gains;
    study.global =
        global_ == "crs2" ? identification::GlobalAlgorithm::kCrs2 : identification::GlobalAlgorithm::kDirectL;
    study.local =
        local_ == "cobyla" ? identification::LocalAlgorithm::kCobyla : identification::LocalAlgorithm::kBobyqa;
    study.global_name = global_;
    study.local_name = local_;
    study.heights_text = heights_;
    study.budget = budget_;
    study.global_fraction = global_fraction_;
    study.seed = seed_;
    const double peak_limit_n = 1.5 * std::abs(scenarios.front().controller.force.desired_force_n);

    // A progress bar per set (experiments/report/progress_bar.hpp) and the study's lines on stderr.
    std::unique_ptr<experiments::ProgressBar> bar;
    experiments::TuneObserver observer;
    observer.set_started = [&](const std::string&) {
      bar = std::make_unique<experiments::ProgressBar>(budget_, "evals");
    };
    observer.step = [&](const std::string& label, const identification::TuningStep& s) {
      char note[128];
      // Until a set meets the first-contact peak limit (and the margin) there is no best cost to show.
      if (std::isnan(s.best))
        std::snprintf(note, sizeof note, "%snone within the %.1f N peak%s yet (%s)", label.c_str(), peak_limit_n,
                      min_gain_margin_ > 0.0 ? " and the margin" : "", s.phase.c_str());
      else
        std::snprintf(note, sizeof note, "%sbest cost %.4f (%s)", label.c_str(), s.best, s.phase.c_str());
      bar->update(s.index, note);
    };
    observer.set_finished = [&](const std::string&) {
      bar->finish();
      bar.reset();
    };
    observer.log = [](const std::string& line) { std::cerr << line << "\n"; };
    const experiments::TuneStudyResult result = experiments::run_tune_study(study, *executor, observer);
    const Parameters& p = result.params;
    const std::string& header = result.header;
    const std::vector<experiments::TunedSet>& sets = result.sets;
    const auto& named = result.named;
    const auto& rows = result.rows;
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
  ConditionOptions conditions_;
  double min_gain_margin_ = 0.0;
  bool latency_given_ = false;
  std::vector<double> schedule_reference_;  ///< empty: 1000 N/m
  double latency_reference_ = -1.0;         ///< < 0: the default (see --latency-reference)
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
