// hrcscan identify-friction: the surface's kinetic friction from sliding rows (Eq. 24 or a robust fit).

#include <iostream>
#include <nlohmann/json.hpp>

#include "core/config/parameters_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/verb.hpp"
#include "identification/friction_report.hpp"

namespace hrcscan::cli {

class IdentifyFrictionVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--samples", samples_, "friction samples CSV: qw,qx,qy,qz,vx,vy,fx,fy,fz,tx,ty,tz")->required();
    app.add_option("--load", load_, "parameters YAML with the load section (from hrcscan calibrate)")->required();
    app.add_option("--out", out_, "parameters YAML to write (the friction section)")->required();
    app.add_option("--method", method_, "robust (outlier-rejecting Coulomb fit) or paper (Eq. 24)")
        ->check(CLI::IsMember({"robust", "paper"}))
        ->capture_default_str();
    app.add_option("--static-speed", options_.static_speed_mps, "rows slower than this are static (m/s)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_flag("--json", json_, "also print the result as JSON on stdout");
  }

  int run() override {
    using namespace identification;
    if (!YamlReader::load(load_).has("load"))
      throw InputError(load_, "key load: missing (expected the output of hrcscan calibrate)");
    const LoadParameters load = load_parameters(load_).load;
    const FrictionSamples samples = read_friction_samples(samples_);
    const FrictionResult result = method_ == "paper" ? identify_friction_paper(samples, load, options_)
                                                     : identify_friction_robust(samples, load, options_);
    write_file_atomically(out_, friction_yaml(result));
    if (json_)
      std::cout << friction_json(result).dump(2) << "\n";
    else
      std::cerr << friction_summary(result) << "wrote " << out_ << "\n";
    return 0;
  }

 private:
  std::string samples_, load_, out_, method_ = "robust";
  identification::FrictionOptions options_;
  bool json_ = false;
};

HRCSCAN_REGISTER_VERB(IdentifyFrictionVerb, "identify-friction",
                      "Identify the kinetic friction coefficient of the surface from sliding rows")

}  // namespace hrcscan::cli
