#pragma once
// The simulated robot as read from its URDF, once: the arm the physics engine builds
// (ArmModel) and the kinematic chain to the tool (SerialChain), both immutable, shared by
// every World built from the same (URDF, tool link, F/T joint) — a tune builds thousands
// of Worlds and each used to parse the URDF twice. RobotModelCache hands out one model per
// such key to any number of threads.
//
//   sim::RobotModelCache robots;                        // owned by the study
//   sim::World world(config, robots.get(config));       // on any thread

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "core/robot/kinematics.hpp"
#include "sim/arm_model.hpp"
#include "sim/world_config.hpp"

namespace hrcscan::sim {

struct RobotModel {
  std::filesystem::path urdf;  ///< the file both were read from
  std::string tcp_link;
  std::string ft_joint;
  ArmModel arm;       ///< as the URDF has it (a World applies its config's load overrides to a copy)
  SerialChain chain;  ///< from the URDF's root to tcp_link: 6 joints
};

/// The URDF a World of `config` reads: config.urdf, or the shipped Elite EC66 if empty.
std::filesystem::path world_urdf_path(const WorldConfig& config);

/// Reads the robot of `config` (world_urdf_path, tcp_link, ft_joint). Throws InputError
/// naming the file, as load_arm_model and SerialChain::from_urdf_file do, or if the chain to
/// the tool does not have 6 joints.
std::shared_ptr<const RobotModel> load_robot_model(const WorldConfig& config);

/// Whether `model` is what load_robot_model(config) would read.
bool robot_model_matches(const RobotModel& model, const WorldConfig& config);

/// One RobotModel per (URDF path, tool link, F/T joint), read on first use. Thread-safe:
/// get() may be called from any number of threads (a first read holds the others back). A
/// read that throws is not kept: the next get() of that key reads again (and throws again).
class RobotModelCache {
 public:
  std::shared_ptr<const RobotModel> get(const WorldConfig& config);

 private:
  using Key = std::tuple<std::string, std::string, std::string>;
  std::mutex mutex_;
  std::map<Key, std::shared_ptr<const RobotModel>> models_;
};

}  // namespace hrcscan::sim
