// hrcscan calibrate: load and F/T bias from static samples (Eqs. 5–16, or the robust Ceres fit).

#include <iostream>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/verb.hpp"
#include "identification/calibration_report.hpp"
#include "identification/ceres_calibration.hpp"
#include "identification/least_squares_calibration.hpp"

namespace hrcscan::cli {

class CalibrateVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--samples", samples_, "calibration samples CSV: qw,qx,qy,qz,fx,fy,fz,tx,ty,tz")->required();
    app.add_option("--out", out_, "parameters YAML to write (the load section)")->required();
    app.add_option("--method", method_, "ceres (robust, with standard deviations) or ls (the paper's Eqs. 5-16)")
        ->check(CLI::IsMember({"ceres", "ls"}))
        ->capture_default_str();
    app.add_flag("--estimate-tilt", tilt_, "also estimate the base tilt (two angles; ceres only)");
    app.add_flag("--json", json_, "also print the result as JSON on stdout");
  }

  int run() override {
    using namespace identification;
    if (tilt_ && method_ == "ls") throw InputError("--estimate-tilt", "needs --method ceres");
    const CalibrationSamples samples = read_calibration_samples(samples_);
    CalibrationResult result;
    if (method_ == "ls") {
      result = calibrate_least_squares(samples);
    } else {
      CeresCalibrationOptions options;
      options.estimate_tilt = tilt_;
      result = calibrate_ceres(samples, options);
    }
    write_file_atomically(out_, calibration_yaml(result));
    if (json_)
      std::cout << calibration_json(result).dump(2) << "\n";
    else
      std::cerr << calibration_summary(result) << "wrote " << out_ << "\n";
    return 0;
  }

 private:
  std::string samples_, out_, method_ = "ceres";
  bool tilt_ = false, json_ = false;
};

HRCSCAN_REGISTER_VERB(CalibrateVerb, "calibrate", "Identify the load (G, centre of gravity) and the F/T biases")

}  // namespace hrcscan::cli
