// hrcscan verify-physics: the simulator checked against closed forms (Hooke,
// Coulomb, gravity on the sensor, step-size convergence, determinism, IK,
// motor limits). One row per check; exit 1 if any fails.

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "experiments/cli/verb.hpp"
#include "sim/physics_checks.hpp"

namespace hrcscan::cli {

class VerifyPhysicsVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_flag("--json", json_, "print the rows as a JSON array of {name, measured, expected, tolerance, pass}");
    app.add_option("--check", only_, "run only these checks (repeatable)")
        ->check(CLI::IsMember(sim::physics_check_names()));
    app.add_option("--urdf", urdf_, "the arm (default: the shipped Elite EC66)");
  }

  int run() override {
    std::vector<sim::CheckResult> rows;
    if (only_.empty()) {
      rows = sim::run_physics_checks(urdf_);
    } else {
      for (const auto& name : only_) rows.push_back(sim::run_physics_check(name, urdf_));
    }
    bool all = true;
    for (const auto& r : rows) all = all && r.pass;
    if (json_) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& r : rows)
        out.push_back({{"name", r.name},
                       {"measured", r.measured},
                       {"expected", r.expected},
                       {"tolerance", r.tolerance},
                       {"pass", r.pass},
                       {"detail", r.detail}});
      std::cout << out.dump(2) << "\n";
    } else {
      std::printf("%-22s %14s %14s %12s  %s\n", "name", "measured", "expected", "tolerance", "pass");
      for (const auto& r : rows)
        std::printf("%-22s %14.6g %14.6g %12.4g  %s\n    %s\n", r.name.c_str(), r.measured, r.expected, r.tolerance,
                    r.pass ? "yes" : "NO", r.detail.c_str());
    }
    return all ? 0 : 1;
  }

 private:
  bool json_ = false;
  std::vector<std::string> only_;
  std::string urdf_;
};

HRCSCAN_REGISTER_VERB(VerifyPhysicsVerb, "verify-physics", "Check the simulator against Hooke, Coulomb and gravity")

}  // namespace hrcscan::cli
