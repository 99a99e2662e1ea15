// The haptic packet version 2 (core/drivers/HAPTIC_PACKET.md): the documented
// test vectors byte for byte, the documented Python sender run against the C++
// receiver, the key file (format, mode, errors), `hrcscan keygen`, the deploy
// YAML's haptic rules (exit 2, one line), and the Touch bridge's send thread.
// The attacks themselves are in faults_haptic_auth.cpp (label `faults`).

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/drivers/haptic_send_thread.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/io/input_error.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/haptic_auth_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;
using drivers::HapticVerdict;

const char* const kVectorRows[] = {"4852434802000000efcdab8967452301", "2a00000000000000000000000000f83f",
                                   "000000000000c03f000000000000d0bf", "000000000000e03f000000000000e03f",
                                   "000000000000e03f000000000000e03f", "000000000000e03f0100000000000000",
                                   "5ccdd130ac94eeceb41fcfe06d14c503", "d8fd113949b056d2087c62d9623d4389"};
const char* const kVectorMac = "5ccdd130ac94eeceb41fcfe06d14c503d8fd113949b056d2087c62d9623d4389";
const char* const kVectorV1 =
    "48524348010000002a00000000000000000000000000f83f000000000000c03f000000000000d0bf000000000000e03f000000000000e0"
    "3f000000000000e03f000000000000e03f000000000000e03f0100000000000000";

std::string doc_text() { return read_text(fs::path(HRCSCAN_SOURCE_DIR) / "core/drivers/HAPTIC_PACKET.md"); }

/// The doc's Python sender: the first ```python block.
std::string doc_python() {
  const std::string doc = doc_text();
  const std::size_t begin = doc.find("```python\n");
  if (begin == std::string::npos) return "";
  const std::size_t start = begin + 10;
  const std::size_t end = doc.find("```", start);
  return end == std::string::npos ? "" : doc.substr(start, end - start);
}

TEST(HapticPacketV2, EncodesTheDocumentedTestVector) {
  std::uint8_t b[drivers::haptic_packet::kV2Bytes];
  drivers::encode_haptic_packet_v2(vector_packet(), vector_key(), b);
  std::string expected;
  for (const char* row : kVectorRows) expected += row;
  EXPECT_EQ(to_hex(b, sizeof(b)), expected);
  EXPECT_EQ(to_hex(b + 96, 32), kVectorMac);
  std::uint8_t mac[32];
  ASSERT_TRUE(drivers::haptic_mac(vector_key(), b, 96, mac));
  EXPECT_EQ(to_hex(mac, 32), kVectorMac);

  std::uint8_t v1[drivers::haptic_packet::kBytes];
  drivers::HapticPacket p = vector_packet();
  drivers::encode_haptic_packet(p, v1);
  EXPECT_EQ(to_hex(v1, sizeof(v1)), kVectorV1);

  // The document states the same bytes (it cannot drift from the code).
  const std::string doc = doc_text();
  for (const char* row : kVectorRows) EXPECT_NE(doc.find(row), std::string::npos) << row;
  EXPECT_NE(doc.find(kVectorMac), std::string::npos);
  EXPECT_NE(doc.find(kVectorV1), std::string::npos);
  EXPECT_NE(doc.find(drivers::haptic_key_hex(vector_key())), std::string::npos);
}

TEST(HapticPacketV2, DecodesTheDocumentedTestVector) {
  std::string hex;
  for (const char* row : kVectorRows) hex += row;
  std::uint8_t b[128];
  for (std::size_t i = 0; i < 128; ++i) b[i] = static_cast<std::uint8_t>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  const drivers::HapticKey key = vector_key();
  drivers::HapticReceiverState state;
  state.have_packet = true;  // a session already running, released: the vector is a new session with the clutch held
  state.version = 2;
  state.session_id = 0x0123456789abcdefull;
  state.sequence = 41;
  drivers::HapticPacket p;
  std::uint64_t lost = 99;
  ASSERT_EQ(drivers::decode_haptic_datagram(b, sizeof(b), &key, state, 0.0, p, lost), HapticVerdict::kAccepted);
  EXPECT_EQ(lost, 0u);
  EXPECT_EQ(p.session_id, 0x0123456789abcdefull);
  EXPECT_EQ(p.sequence, 42u);
  EXPECT_EQ(p.time_s, 1.5);
  EXPECT_EQ(p.sample.p_TB, Vec3(0.125, -0.25, 0.5));
  EXPECT_EQ(p.sample.q_TB_TT.coeffs(), Quat(0.5, 0.5, 0.5, 0.5).coeffs());
  EXPECT_TRUE(p.sample.button);
  EXPECT_EQ(state.sequence, 42u);
}

TEST(HapticPacketV2, DocumentedPythonPackReproducesTheVector) {
  const std::string code = doc_python();
  ASSERT_NE(code.find("def pack_v2"), std::string::npos) << "no Python sender in HAPTIC_PACKET.md";
  const fs::path dir = fresh_test_dir("hrcscan_haptic_auth", "pyvector");
  std::ofstream(dir / "sender.py") << code;
  ChildProcess py({"/usr/bin/python3", "-c",
                   "import runpy, sys\n"
                   "g = runpy.run_path(sys.argv[1], run_name='doc')\n"
                   "sys.stdout.write(g['pack_v2'](bytes(range(32)), 0x0123456789abcdef, 42, 1.5, "
                   "(0.125, -0.25, 0.5), (0.5, 0.5, 0.5, 0.5), 1).hex())\n",
                   (dir / "sender.py").string()},
                  dir);
  ASSERT_EQ(py.wait(30.0), 0) << py.stderr_text();
  std::string expected;
  for (const char* row : kVectorRows) expected += row;
  EXPECT_EQ(read_text(dir / "stdout.txt"), expected);
  fs::remove_all(dir);
}

TEST(HapticPacketV2, DocumentedPythonSenderDrivesTheCxxReceiver) {
  const std::string code = doc_python();
  ASSERT_FALSE(code.empty());
  const fs::path dir = fresh_test_dir("hrcscan_haptic_auth", "pysender");
  std::ofstream(dir / "sender.py") << code;
  const drivers::HapticKey key = drivers::random_haptic_key();
  write_key(dir / "haptic.key", key);
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 5.0;
  o.start_timeout_s = 20.0;
  o.key = key;
  drivers::HapticUdpDevice rx(o);
  ChildProcess py({"/usr/bin/python3", (dir / "sender.py").string(), (dir / "haptic.key").string(), "127.0.0.1",
                   std::to_string(rx.port()), "300"},
                  dir);
  ASSERT_TRUE(py.started());
  ASSERT_NO_THROW(rx.wait_for_first()) << py.stderr_text();
  ASSERT_EQ(py.wait(60.0), 0) << py.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  HapticReading r;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_NEAR(r.sample.p_TB.head<2>().norm(), 0.02, 1e-12);  // the doc's stand-in device: a 2 cm circle
  EXPECT_FALSE(r.sample.button);
  const drivers::HapticUdpStats s = rx.stats();
  EXPECT_GT(s.packets, 100);
  EXPECT_EQ(s.packets + s.lost, 300) << "sequence 0..299 of one session";
  EXPECT_EQ(s.rejected(), 0) << s.last_rejected;
  EXPECT_EQ(s.malformed, 0) << s.last_malformed;
  EXPECT_EQ(s.restarts, 0);
  fs::remove_all(dir);
}

TEST(HapticPacketV2, SenderSignsAndReceiverAccepts) {
  const drivers::HapticKey key = drivers::random_haptic_key();
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 1.0;
  o.key = key;
  drivers::HapticUdpDevice rx(o);
  drivers::HapticUdpSender tx("127.0.0.1", rx.port(), key);
  EXPECT_TRUE(tx.authenticated());
  EXPECT_NE(tx.session_id(), 0u);
  HapticSample s;
  s.p_TB = Vec3(0.1, 0.2, 0.3);
  std::string error;
  ASSERT_TRUE(tx.send(s, 0.0, 0, error)) << error;
  rx.wait_for_first();
  s.button = true;
  s.p_TB.x() = 0.11;
  ASSERT_TRUE(tx.send(s, 0.001, 0, error));
  wait_until([&] { return rx.stats().packets >= 2; });  // the receiver thread has taken the second
  HapticReading r;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_DOUBLE_EQ(r.sample.p_TB.x(), 0.11);
  EXPECT_TRUE(r.sample.button);
  EXPECT_EQ(rx.stats().packets, 2);
  EXPECT_EQ(rx.stats().rejected(), 0) << rx.stats().last_rejected;
}

TEST(HapticUdpDevice, RefusesNoKeyOffLoopbackAndAnAnySenderFilter) {
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.bind_address = "0.0.0.0";
  EXPECT_THROW(drivers::HapticUdpDevice{o}, drivers::DriverError);
  o.bind_address = "127.0.0.1";
  o.sender_address = "0.0.0.0";
  EXPECT_THROW(drivers::HapticUdpDevice{o}, drivers::DriverError);
  EXPECT_TRUE(drivers::is_loopback_ipv4("127.0.0.1"));
  EXPECT_TRUE(drivers::is_loopback_ipv4("127.255.0.9"));
  EXPECT_FALSE(drivers::is_loopback_ipv4("0.0.0.0"));
  EXPECT_FALSE(drivers::is_loopback_ipv4("192.168.1.10"));
  EXPECT_FALSE(drivers::is_loopback_ipv4("localhost"));
}

// --- the key file ---

TEST(HapticKeyFile, RoundTripsAndNamesEveryProblem) {
  const fs::path dir = fresh_test_dir("hrcscan_haptic_auth", "keyfile");
  const drivers::HapticKey key = drivers::random_haptic_key();
  write_key(dir / "k", key);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "k").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(drivers::load_haptic_key_file(dir / "k"), key);
  EXPECT_EQ(read_text(dir / "k"), drivers::haptic_key_hex(key) + "\n");

  const auto write_mode = [&](const std::string& name, const std::string& text, mode_t mode) {
    std::ofstream(dir / name) << text;
    ::chmod((dir / name).c_str(), mode);
    return dir / name;
  };
  EXPECT_EQ(drivers::load_haptic_key_file(write_mode("upper", std::string(64, 'A'), 0400))[0], 0xAA);
  EXPECT_EQ(drivers::load_haptic_key_file(write_mode("crlf", std::string(64, '0') + "\r\n", 0600))[31], 0);

  std::string e = key_file_error(dir / "missing");
  EXPECT_NE(e.find((dir / "missing").string()), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;
  e = key_file_error(write_mode("open", drivers::haptic_key_hex(key), 0644));
  EXPECT_NE(e.find("mode 0644"), std::string::npos) << e;
  EXPECT_NE(e.find("chmod 600"), std::string::npos) << e;
  e = key_file_error(write_mode("group", drivers::haptic_key_hex(key), 0640));
  EXPECT_NE(e.find("mode 0640"), std::string::npos) << e;
  e = key_file_error(write_mode("short", std::string(63, 'a'), 0600));
  EXPECT_NE(e.find("63 hex digits, expected 64"), std::string::npos) << e;
  e = key_file_error(write_mode("long", std::string(66, 'a'), 0600));
  EXPECT_NE(e.find("66 hex digits"), std::string::npos) << e;
  e = key_file_error(write_mode("nonhex", std::string(10, 'a') + "x" + std::string(53, 'a'), 0600));
  EXPECT_NE(e.find("character 11 is not a hexadecimal digit"), std::string::npos) << e;
  e = key_file_error(write_mode("twolines", std::string(64, 'a') + "\n\n", 0600));
  EXPECT_NE(e.find("malformed key"), std::string::npos) << e;
  e = key_file_error(write_mode("empty", "", 0600));
  EXPECT_NE(e.find("0 hex digits"), std::string::npos) << e;
  fs::create_directories(dir / "adir");
  ::chmod((dir / "adir").c_str(), 0700);
  e = key_file_error(dir / "adir");
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  fs::remove_all(dir);
}

// --- hrcscan keygen ---

TEST(Keygen, WritesA0600KeyAtomicallyAndRefusesToOverwrite) {
  const fs::path dir = fresh_test_dir("hrcscan_haptic_auth", "keygen");
  const fs::path out = dir / "haptic.key";
  {
    HrcscanProcess p("keygen", {"--out", out.string()}, dir);
    ASSERT_EQ(p.wait(30.0), 0) << p.stderr_text();
  }
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const std::string first = read_text(out);
  ASSERT_EQ(first.size(), 65u);
  EXPECT_NO_THROW(drivers::load_haptic_key_file(out));
  {
    HrcscanProcess p("keygen", {"--out", out.string()}, dir);
    EXPECT_EQ(p.wait(30.0), 2);
    const std::string err = p.stderr_text();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("refusing to overwrite"), std::string::npos) << err;
    EXPECT_NE(err.find("--force"), std::string::npos) << err;
  }
  EXPECT_EQ(read_text(out), first) << "the key was replaced without --force";
  {
    HrcscanProcess p("keygen", {"--out", out.string(), "--force"}, dir);
    ASSERT_EQ(p.wait(30.0), 0) << p.stderr_text();
  }
  const std::string second = read_text(out);
  EXPECT_NE(second, first) << "two keys from the OS random source were equal";
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  // Nothing but the key is left behind (no temporary files).
  long files = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    files += entry.path().filename() != "stderr.txt" && entry.path().filename() != "stdout.txt";
  EXPECT_EQ(files, 1);
  {
    HrcscanProcess p("keygen", {"--help"}, dir);
    EXPECT_EQ(p.wait(30.0), 0);
    EXPECT_NE(read_text(dir / "stdout.txt").find("--out"), std::string::npos);
  }
  {
    HrcscanProcess p("keygen", {"--out", (dir / "no/such/dir/k").string()}, dir);
    EXPECT_EQ(p.wait(30.0), 1);
    EXPECT_NE(p.stderr_text().find("cannot create"), std::string::npos) << p.stderr_text();
  }
  fs::remove_all(dir);
}

// --- the deploy YAML's haptic rules, through the CLI: exit 2, one line naming the key ---

struct BadHaptic {
  std::string name;
  std::string haptic;  ///< the haptic section's lines
  std::string expect;  ///< in the one stderr line
};

TEST(DeployHapticConfig, BadHapticSettingsExitTwoWithOneLine) {
  DeployRig rig("hapticcfg");
  const fs::path dir = rig.dir();
  write_key(dir / "good.key", drivers::random_haptic_key());
  std::ofstream(dir / "open.key") << drivers::haptic_key_hex(drivers::random_haptic_key()) << "\n";
  ::chmod((dir / "open.key").c_str(), 0644);
  std::ofstream(dir / "bad.key") << "not a key\n";
  ::chmod((dir / "bad.key").c_str(), 0600);
  const std::vector<BadHaptic> cases = {
      {"nonloopback_without_key", "  bind_address: 0.0.0.0\n", "haptic.key_file: missing: bind_address 0.0.0.0"},
      {"lan_without_key", "  bind_address: 192.168.10.5\n", "is not a loopback address"},
      {"any_sender", "  sender_address: 0.0.0.0\n  key_file: good.key\n", "haptic.sender_address: 0.0.0.0"},
      {"open_key", "  key_file: open.key\n", "mode 0644"},
      {"missing_key", "  key_file: nowhere.key\n", "nowhere.key: cannot read the haptic key file"},
      {"malformed_key", "  key_file: bad.key\n", "bad.key: malformed key"},
      {"key_not_a_string", "  key_file: [1, 2]\n", "haptic.key_file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path config = dir / (c.name + ".yaml");
    std::ofstream(config) << "period_s: 0.02\nlog: " << (dir / (c.name + ".csv")).string()
                          << "\ncontroller: " << HRCSCAN_DATA_DIR << "/config/controller.yaml\nhaptic:\n"
                          << c.haptic;
    DeployProcess deploy({"--config", config.string(), kUnvalidated}, dir);
    EXPECT_EQ(deploy.wait(15.0), 2);
    const std::string err = deploy.stderr_text();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
    EXPECT_NE(err.find(config.filename().string()), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / (c.name + ".csv")));
  }
}

// --- the Touch bridge's send thread ---

TEST(HapticSendThread, SendsEveryPostedSampleInOrderFromItsOwnThread) {
  const drivers::HapticKey key = drivers::random_haptic_key();
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 5.0;
  o.key = key;
  drivers::HapticUdpDevice rx(o);
  drivers::HapticUdpSender tx("127.0.0.1", rx.port(), key);
  constexpr int kSamples = 200;
  {
    drivers::HapticSendThread sending(tx);
    for (int i = 0; i < kSamples; ++i) {
      HapticSample s;
      s.p_TB = Vec3(0.001 * i, 0, 0);
      while (!sending.post(s, 0.001 * i, 0)) std::this_thread::yield();  // never blocks: retry if full
      if (i % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    sending.stop();  // sends what is queued
    EXPECT_EQ(sending.sent(), kSamples);
    EXPECT_EQ(sending.send_errors(), 0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const drivers::HapticUdpStats s = rx.stats();
  EXPECT_EQ(s.packets + s.lost, kSamples);
  EXPECT_EQ(s.out_of_order, 0);
  EXPECT_EQ(s.rejected(), 0) << s.last_rejected;
  HapticReading r;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_DOUBLE_EQ(r.sample.p_TB.x(), 0.001 * (kSamples - 1));
}

TEST(HapticSendThread, AFullRingDropsAndCountsWithoutBlockingTheProducer) {
  // A sender to a port nobody reads is fast; to see the ring fill, post more than it holds
  // before the thread can run: the surplus is dropped, counted, and post() returns at once.
  drivers::HapticUdpSender tx("127.0.0.1", free_udp_port());
  drivers::HapticSendThread sending(tx);
  long accepted = 0, refused = 0;
  for (std::uint32_t i = 0; i < 100 * drivers::HapticSendThread::kCapacity; ++i) {
    (sending.post(HapticSample{}, 0.0, 0) ? accepted : refused) += 1;
  }
  sending.stop();
  EXPECT_GT(refused, 0);
  EXPECT_EQ(sending.dropped(), refused);
  EXPECT_EQ(sending.sent() + sending.send_errors(), accepted);
  EXPECT_EQ(accepted + refused, 100L * drivers::HapticSendThread::kCapacity);
}

}  // namespace
}  // namespace hrcscan::emulator
