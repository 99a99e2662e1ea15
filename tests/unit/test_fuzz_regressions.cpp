// Defects the libFuzzer harnesses of tests/fuzz/ found, each reproduced with its input
// (also kept in tests/fuzz/corpus/NAME/regress-*, so the fuzzers start from it).

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/config/parameters_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/drivers/byte_order.hpp"
#include "core/drivers/netft_config_page.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"
#include "core/robot/kinematics.hpp"
#include "core/deploy/deploy_config.hpp"

namespace hrcscan {
namespace {

std::vector<std::uint8_t> rdt_record(std::uint32_t seq, std::uint32_t ft_seq) {
  std::vector<std::uint8_t> r(drivers::rdt::kRecordBytes, 0);
  drivers::store_be<std::uint32_t>(r.data(), seq);
  drivers::store_be<std::uint32_t>(r.data() + 4, ft_seq);
  return r;
}

// fuzz_rdt_record, corpus/rdt_record/regress-late-before-first: a record older than
// the first one the driver saw (rdt_sequence 1, then 0) took back a drop that had never
// been counted, and `dropped` went to -1.
TEST(FuzzRegression, RdtRecordOlderThanTheFirstIsOutOfOrderNotAnUndrop) {
  drivers::NetFtOptions options;
  options.stale_s = 1e9;
  drivers::NetFtSensor sensor(options);
  const auto first = rdt_record(1, 100), older = rdt_record(0, 0x232);
  sensor.ingest(first.data(), first.size(), 0.001);
  sensor.ingest(older.data(), older.size(), 0.002);
  drivers::NetFtStats s = sensor.stats();
  EXPECT_EQ(s.records, 1);
  EXPECT_EQ(s.out_of_order, 1);
  EXPECT_EQ(s.dropped, 0);
  // A real gap after it is still counted, and a late record filling it takes it back.
  const auto fourth = rdt_record(4, 103), third = rdt_record(3, 102);
  sensor.ingest(fourth.data(), fourth.size(), 0.003);
  EXPECT_EQ(sensor.stats().dropped, 2);
  sensor.ingest(third.data(), third.size(), 0.004);
  s = sensor.stats();
  EXPECT_EQ(s.dropped, 1);
  EXPECT_EQ(s.out_of_order, 2);
}

// fuzz_deploy_config, corpus/deploy_config/regress-controller-directory.yaml: a deploy
// file whose controller `file` is a directory let std::ios_base::failure ("basic_filebuf::
// underflow error reading the file: Is a directory") escape from inside yaml-cpp: the CLI
// printed "error:" and exited 1, naming neither the file nor the key.
std::string input_error_of(const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FuzzRegression, AFileThatIsADirectoryIsAnInputErrorNamingIt) {
  const std::filesystem::path deploy_dir = std::filesystem::path(HRCSCAN_DATA_DIR) / "deploy";
  const std::string err = input_error_of([&] {
    (void)deploy::parse_deploy_config("period_s: 0.02\ncontroller: {file: ../config/}\n", "d.yaml", deploy_dir);
  });
  EXPECT_NE(err.find("../config/: is a directory, expected a YAML file"), std::string::npos) << err;
  // Every loader that reads a file by path says the same.
  const std::filesystem::path dir = HRCSCAN_DATA_DIR;
  EXPECT_NE(input_error_of([&] { (void)YamlReader::load(dir); }).find("is a directory"), std::string::npos);
  EXPECT_NE(input_error_of([&] { (void)CsvTable::read(dir); }).find("is a directory"), std::string::npos);
  EXPECT_NE(input_error_of([&] { (void)SerialChain::from_urdf_file(dir); }).find("is a directory"), std::string::npos);
  // A device is not a file either (/dev/zero would never end).
  EXPECT_NE(input_error_of([] { (void)YamlReader::load("/dev/zero"); }).find("not a regular file"), std::string::npos);
}

// fuzz_parameters, corpus/parameters/regress-list-key.yaml: a mapping key that is not
// a name (`[a]: 1` in a flow mapping) made reject_unknown's as<std::string>() throw
// YAML::BadConversion past InputError ("yaml-cpp: error at line 7: bad conversion", exit 1).
TEST(FuzzRegression, AKeyThatIsAListIsAnInputErrorNamingThePlace) {
  const std::string crash =
      "gains:\n  kp: 3.8\n  ki: 13.2\n  kd: 1.0\n  damping_ns_per_m: 54.2\n"
      "  validated: {latency_s: [0.02, 0.02],!stiffness_n_per_m: [300, 3000]}\n";
  EXPECT_NE(input_error_of([&] { (void)parse_parameters(crash, "p.yaml"); }).find("p.yaml"), std::string::npos);
  const std::string err =
      input_error_of([] { (void)parse_parameters("gains: {kp: 0.1, validated: {[a]: 1}}\n", "p.yaml"); });
  EXPECT_NE(err.find("p.yaml: key gains.validated.?: expected a key name, got a list"), std::string::npos) << err;
  // The same through an overlay (a deploy file's inline controller keys on controller.yaml).
  const std::filesystem::path deploy_dir = std::filesystem::path(HRCSCAN_DATA_DIR) / "deploy";
  const std::string overlay = input_error_of([&] {
    (void)deploy::parse_deploy_config("controller: {file: ../config/controller.yaml, {x: 1}: 2}\n", "d.yaml",
                                      deploy_dir);
  });
  EXPECT_NE(overlay.find("expected a key name, got a mapping"), std::string::npos) << overlay;
}

// fuzz_urdf, corpus/urdf/regress-joint-loop.urdf: joints that form a loop. urdfdom
// accepted a joint whose parent is its child: its model never freed (a shared_ptr cycle,
// LeakSanitizer), and a chain asked to start at that link (deploy's robot.base_link)
// walked it for ever. A failed parse of the loop inside urdfdom still leaks in urdfdom
// (tests/fuzz/lsan.supp); that input must at least be an InputError.
TEST(FuzzRegression, AUrdfWhoseJointsFormALoopIsRefused) {
  const std::string loop =
      "<robot name='loop'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<joint name='j2' type='revolute'><parent link='c'/><child link='c'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>";
  for (const char* base : {"", "a", "c"}) {
    const std::string err = input_error_of([&] { (void)SerialChain::from_urdf_string(loop, "l.urdf", base, ""); });
    EXPECT_NE(err.find("l.urdf: malformed URDF (link 'c' is its own ancestor: the joints form a loop)"),
              std::string::npos)
        << err;
  }
  const std::filesystem::path crash =
      std::filesystem::path(HRCSCAN_SOURCE_DIR) / "tests/fuzz/corpus/urdf/regress-joint-loop.urdf";
  const std::string err = input_error_of([&] { (void)SerialChain::from_urdf_file(crash); });
  EXPECT_NE(err.find("malformed URDF"), std::string::npos) << err;
}

// Seen while writing fuzz_netft_config_page (not a crash): a status line with a '\r'
// before its code made the error message the whole reply (up to 256 KiB in one line).
TEST(FuzzRegression, NetFtHttpStatusErrorIsOneShortLine) {
  drivers::NetFtConfiguration config;
  std::string error;
  const std::string reply = "HTTP/1.\r\n404 " + std::string(1000, 'x');
  EXPECT_EQ(drivers::parse_netft_config_reply(reply, config, error), drivers::ConfigPageResult::kMalformed);
  EXPECT_LE(error.size(), 100u) << error;
  EXPECT_EQ(error.rfind("HTTP status ", 0), 0u) << error;
  error.clear();
  EXPECT_EQ(drivers::parse_netft_config_reply("HTTP/1.0 404 Not Found\r\n\r\n", config, error),
            drivers::ConfigPageResult::kMalformed);
  EXPECT_EQ(error, "HTTP status 404 Not Found");
  const std::string ok = "HTTP/1.0 200 OK\r\n\r\n<cfgcpf>2</cfgcpf><cfgcpt>3</cfgcpt>";
  ASSERT_EQ(drivers::parse_netft_config_reply(ok, config, error), drivers::ConfigPageResult::kOk) << error;
  EXPECT_EQ(config.counts_per_force, 2.0);
  EXPECT_EQ(config.counts_per_torque, 3.0);
}

}  // namespace
}  // namespace hrcscan
