// deploy.yaml's haptic block: key_file is read (relative to the YAML) into the
// receiver's options; a loopback bind without one stays version 1; the errors
// name the file and key (the CLI's exit 2 is tested in tests/emulator/test_haptic_auth.cpp).

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/drivers/haptic_key_file.hpp"
#include "core/io/input_error.hpp"
#include "core/deploy/deploy_config.hpp"

namespace hrcscan {
namespace {

namespace fs = std::filesystem;

std::string controller() { return std::string("controller: ") + HRCSCAN_DATA_DIR + "/config/controller.yaml\n"; }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hrcscan_unit_haptic_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(DeployHapticConfig, KeyFileIsReadRelativeToTheYaml) {
  const fs::path dir = fresh_dir("key");
  const drivers::HapticKey key = drivers::random_haptic_key();
  drivers::write_haptic_key_file(dir / "haptic.key", key, false);
  const deploy::DeployConfig c = deploy::parse_deploy_config(
      controller() + "haptic:\n  bind_address: 0.0.0.0\n  key_file: haptic.key\n", "deploy.yaml", dir);
  ASSERT_TRUE(c.haptic.key.has_value());
  EXPECT_EQ(*c.haptic.key, key);
  EXPECT_EQ(c.haptic.bind_address, "0.0.0.0");
  fs::remove_all(dir);
}

TEST(DeployHapticConfig, LoopbackWithoutAKeyStaysVersionOne) {
  const deploy::DeployConfig c = deploy::parse_deploy_config(controller(), "deploy.yaml", ".");
  EXPECT_FALSE(c.haptic.key.has_value());
  const deploy::DeployConfig d =
      deploy::parse_deploy_config(controller() + "haptic:\n  bind_address: 127.0.0.5\n", "deploy.yaml", ".");
  EXPECT_FALSE(d.haptic.key.has_value());
}

TEST(DeployHapticConfig, ErrorsNameTheFileTheKeyAndTheProblem) {
  const fs::path dir = fresh_dir("errors");
  std::ofstream(dir / "open.key") << drivers::haptic_key_hex(drivers::random_haptic_key()) << "\n";
  ::chmod((dir / "open.key").c_str(), 0604);
  const auto error = [&](const std::string& haptic) -> std::string {
    try {
      deploy::parse_deploy_config(controller() + "haptic:\n" + haptic, "deploy.yaml", dir);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string e = error("  bind_address: 10.0.0.2\n");
  EXPECT_EQ(e.rfind("deploy.yaml: key haptic.key_file: missing: bind_address 10.0.0.2", 0), 0u) << e;
  e = error("  key_file: open.key\n");
  EXPECT_NE(e.find("haptic.key_file"), std::string::npos) << e;
  EXPECT_NE(e.find((dir / "open.key").string()), std::string::npos) << e;
  EXPECT_NE(e.find("mode 0604"), std::string::npos) << e;
  e = error("  sender_address: 0.0.0.0\n");
  EXPECT_NE(e.find("key haptic.sender_address: 0.0.0.0 is not a sender"), std::string::npos) << e;
  e = error("  key_file: absent.key\n");
  EXPECT_NE(e.find("absent.key: cannot read the haptic key file"), std::string::npos) << e;
  EXPECT_NE(e.find("hrcscan keygen"), std::string::npos) << e;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hrcscan
