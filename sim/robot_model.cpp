#include "sim/robot_model.hpp"

#include "core/io/input_error.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::sim {

std::filesystem::path world_urdf_path(const WorldConfig& config) {
  return config.urdf.empty() ? shipped_data_dir() / "robots" / "elite_ec66.urdf" : config.urdf;
}

std::shared_ptr<const RobotModel> load_robot_model(const WorldConfig& config) {
  const std::filesystem::path urdf = world_urdf_path(config);
  // The two readers in the order a World always read them (the same errors for a bad file).
  ArmModel arm = load_arm_model(urdf, config.tcp_link, config.ft_joint);
  SerialChain chain = SerialChain::from_urdf_file(urdf, "", config.tcp_link);
  if (chain.dof() != 6) throw InputError(urdf.string(), "expected a 6-DoF chain to the tool");
  return std::make_shared<const RobotModel>(
      RobotModel{urdf, config.tcp_link, config.ft_joint, std::move(arm), std::move(chain)});
}

bool robot_model_matches(const RobotModel& model, const WorldConfig& config) {
  return model.urdf == world_urdf_path(config) && model.tcp_link == config.tcp_link &&
         model.ft_joint == config.ft_joint;
}

std::shared_ptr<const RobotModel> RobotModelCache::get(const WorldConfig& config) {
  Key key{world_urdf_path(config).string(), config.tcp_link, config.ft_joint};
  const std::lock_guard<std::mutex> lock(mutex_);
  auto it = models_.find(key);
  if (it == models_.end()) it = models_.emplace(std::move(key), load_robot_model(config)).first;
  return it->second;
}

}  // namespace hrcscan::sim
