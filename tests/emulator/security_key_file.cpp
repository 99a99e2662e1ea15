// Issue 23, item 4, labels `emulator` and `security`: the haptic key file is opened with
// O_NOFOLLOW | O_CLOEXEC and checked on the open descriptor (fstat): a symbolic link, a
// FIFO, a file of another owner are refused with one line naming the file — also through
// `hrcscan deploy` (exit 2).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "core/drivers/haptic_key_file.hpp"
#include "core/io/input_error.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/haptic_auth_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;

constexpr uid_t kNobody = 65534;

TEST(HapticKeyFileOwner, TheStatusChecksNameEachProblem) {
  struct stat st {};
  st.st_mode = S_IFREG | 0600;
  st.st_uid = 1000;
  EXPECT_EQ(drivers::check_haptic_key_file_stat(st, 1000, "k"), "");
  const std::string foreign = drivers::check_haptic_key_file_stat(st, 0, "k");
  EXPECT_NE(foreign.find("owned by uid 1000, not by uid 0"), std::string::npos) << foreign;
  st.st_mode = S_IFREG | 0640;
  EXPECT_NE(drivers::check_haptic_key_file_stat(st, 1000, "k").find("mode 0640"), std::string::npos);
  st.st_mode = S_IFIFO | 0600;
  EXPECT_NE(drivers::check_haptic_key_file_stat(st, 1000, "k").find("not a regular file"), std::string::npos);
}

TEST(HapticKeyFileOwner, LinksFifosAndForeignFilesAreRefused) {
  const fs::path dir = fresh_test_dir("hrcscan_security", "keyfile");
  const drivers::HapticKey key = drivers::random_haptic_key();
  write_key(dir / "mine.key", key);
  EXPECT_EQ(drivers::load_haptic_key_file(dir / "mine.key"), key);

  fs::create_symlink(dir / "mine.key", dir / "link.key");  // even to a good key of our own
  std::string e = key_file_error(dir / "link.key");
  EXPECT_NE(e.find((dir / "link.key").string()), std::string::npos) << e;
  EXPECT_NE(e.find("symbolic link"), std::string::npos) << e;

  ASSERT_EQ(::mkfifo((dir / "fifo.key").c_str(), 0600), 0);
  e = key_file_error(dir / "fifo.key");  // returns at once (no writer needed), refused
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;

  if (::geteuid() != 0) GTEST_SKIP() << "not root: cannot give a key file to another user";
  write_key(dir / "foreign.key", key);
  ASSERT_EQ(::chown((dir / "foreign.key").c_str(), kNobody, kNobody), 0);
  e = key_file_error(dir / "foreign.key");
  EXPECT_NE(e.find((dir / "foreign.key").string()), std::string::npos) << e;
  EXPECT_NE(e.find("owned by uid 65534, not by uid 0"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(HapticKeyFileOwner, DeployRefusesAForeignOwnedKeyWithExitTwo) {
  if (::geteuid() != 0) GTEST_SKIP() << "not root: cannot give a key file to another user";
  DeployRig rig("foreign_key");
  const fs::path dir = rig.dir();
  write_key(dir / "foreign.key", drivers::random_haptic_key());
  ASSERT_EQ(::chown((dir / "foreign.key").c_str(), kNobody, kNobody), 0);
  fs::create_symlink(dir / "foreign.key", dir / "link.key");
  for (const std::string name : {"foreign.key", "link.key"}) {
    SCOPED_TRACE(name);
    const fs::path config = dir / (name + ".yaml");
    std::ofstream(config) << "period_s: 0.02\nlog: " << (dir / (name + ".csv")).string()
                          << "\ncontroller: " << HRCSCAN_DATA_DIR
                          << "/config/controller.yaml\nhaptic:\n  key_file: " << name << "\n";
    DeployProcess deploy({"--config", config.string(), kUnvalidated}, dir);
    EXPECT_EQ(deploy.wait(15.0), 2);
    const std::string err = deploy.stderr_text();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(name), std::string::npos) << err;
    EXPECT_NE(err.find(name == "link.key" ? "symbolic link" : "owned by uid 65534"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / (name + ".csv")));
  }
}

}  // namespace
}  // namespace hrcscan::emulator
