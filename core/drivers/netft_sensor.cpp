#include "core/drivers/netft_sensor.hpp"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/netft_config_page.hpp"
#include "core/io/input_error.hpp"
#include "core/io/printable_text.hpp"

namespace hrcscan::drivers {

void encode_rdt_request(std::uint16_t command, std::uint32_t sample_count, std::uint8_t out[8]) {
  store_be<std::uint16_t>(out, rdt::kHeader);
  store_be<std::uint16_t>(out + 2, command);
  store_be<std::uint32_t>(out + 4, sample_count);
}

namespace {

void require_positive(const std::string& where, const char* key, double value, const char* what) {
  if (!(std::isfinite(value) && value > 0.0))
    throw InputError(where, std::string(key) + ": expected " + what + " > 0, got " + std::to_string(value));
}

void require_ipv4(const std::string& where, const char* key, const std::string& address) {
  try {
    (void)ipv4_endpoint(address, 0);
  } catch (const DriverError&) {
    throw InputError(where, std::string(key) + ": expected a numeric IPv4 address, got '" + address + "'");
  }
}

}  // namespace

void NetFtOptions::validate(const std::string& where) const {
  require_ipv4(where, "ft.address", address);
  require_ipv4(where, "ft.local_address", local_address);
  if (port == 0) throw InputError(where, "ft.port: expected a port in 1-65535, got 0");
  require_positive(where, "ft.counts_per_force", counts_per_force, "counts per N");
  require_positive(where, "ft.counts_per_torque", counts_per_torque, "counts per N·m");
  require_positive(where, "ft.stale_s", stale_s, "a staleness limit in s");
  require_positive(where, "ft.start_timeout_s", start_timeout_s, "a timeout in s");
  if (config_port != 0) require_positive(where, "ft.config_timeout_s", config_timeout_s, "a timeout in s");
  if (!(std::isfinite(config_tolerance) && config_tolerance >= 0.0))
    throw InputError(where, "ft.config_tolerance: expected >= 0, got " + std::to_string(config_tolerance));
}

NetFtSensor::NetFtSensor(NetFtOptions options) : options_(std::move(options)) {
  options_.validate("Net F/T");
  error_.reserve(256);
}

NetFtSensor::~NetFtSensor() { stop(); }

void NetFtSensor::check_configuration() {
  config_note_.clear();
  if (options_.config_port == 0) return;
  const std::string where =
      "http://" + options_.address + ":" + std::to_string(options_.config_port) + "/netftapi2.xml";
  NetFtConfiguration c;
  std::string error;
  switch (fetch_netft_configuration(options_.address, options_.config_port, options_.config_timeout_s, c, error)) {
    case ConfigPageResult::kNoAnswer:
      config_note_ = "configuration page " + where + " did not answer (" + error + "): counts per unit not checked";
      return;
    case ConfigPageResult::kMalformed:
      throw DriverError("Net F/T: malformed configuration page " + where + ": " + error);
    case ConfigPageResult::kOk:
      break;
  }
  if (!c.force_unit.empty() && c.force_unit != "N") {
    throw DriverError("Net F/T: the sensor's configuration page " + where + " gives forces in '" +
                      printable_excerpt(c.force_unit, 40) +
                      "' (scfgfu); hrcscan needs N: select a configuration in N and N·m on the sensor");
  }
  if (!c.torque_unit.empty() && c.torque_unit != "Nm" && c.torque_unit != "N-m") {
    throw DriverError("Net F/T: the sensor's configuration page " + where + " gives torques in '" +
                      printable_excerpt(c.torque_unit, 40) +
                      "' (scfgtu); hrcscan needs Nm: select a configuration in N and N·m on the sensor");
  }
  const auto differs = [&](double mine, double theirs) {
    return std::fabs(mine - theirs) > options_.config_tolerance * std::max(std::fabs(mine), std::fabs(theirs));
  };
  char text[320];
  if (differs(options_.counts_per_force, c.counts_per_force) ||
      differs(options_.counts_per_torque, c.counts_per_torque)) {
    std::snprintf(text, sizeof(text),
                  "Net F/T: counts per unit disagree with the sensor's configuration page %s: counts_per_force %.9g "
                  "here vs cfgcpf %.9g there, counts_per_torque %.9g here vs cfgcpt %.9g there",
                  where.c_str(), options_.counts_per_force, c.counts_per_force, options_.counts_per_torque,
                  c.counts_per_torque);
    throw DriverError(text);
  }
  std::snprintf(text, sizeof(text), "configuration page %s: cfgcpf %.9g, cfgcpt %.9g agree with deploy.yaml",
                where.c_str(), c.counts_per_force, c.counts_per_torque);
  config_note_ = text;
}

void NetFtSensor::start() {
  stop();
  check_configuration();
  socket_ = udp_bind(options_.local_address, 0);
  const sockaddr_in sensor = ipv4_endpoint(options_.address, options_.port);
  // A connected UDP socket only receives from the sensor's address and port.
  if (::connect(socket_.fd(), reinterpret_cast<const sockaddr*>(&sensor), sizeof(sensor)) != 0) {
    throw DriverError(errno_message(("Net F/T: connect to " + endpoint_string(sensor)).c_str()));
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sum_ = Wrench{};
    count_ = 0;
    last_rx_s_ = -1.0;
    ft_advance_rx_s_ = -1.0;
    have_sequence_ = false;
    seen_mask_ = 0;
    stats_ = NetFtStats{};
    published_.store(stats_);
    thread_failed_ = false;
    thread_error_.clear();
  }
  failed_ = false;
  error_.clear();
  stop_ = false;
  thread_ = std::thread([this] { run(); });
  std::uint8_t request[rdt::kRequestBytes];
  encode_rdt_request(rdt::kStartRealTime, 0, request);
  if (::send(socket_.fd(), request, sizeof(request), MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof(request))) {
    throw DriverError(errno_message("Net F/T: send start"));
  }
  if (options_.bias_on_start) {
    encode_rdt_request(rdt::kSoftwareBias, 0, request);
    if (::send(socket_.fd(), request, sizeof(request), MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof(request))) {
      throw DriverError(errno_message("Net F/T: send bias"));
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.start_timeout_s);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (thread_failed_) throw DriverError("Net F/T: " + thread_error_);
      if (stats_.records > 0) break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      throw DriverError("Net F/T: no record from " + endpoint_string(sensor) + " within " +
                        std::to_string(options_.start_timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // The mean of the first read covers what arrives from now on.
  std::lock_guard<std::mutex> lock(mutex_);
  sum_ = Wrench{};
  count_ = 0;
}

void NetFtSensor::stop() {
  if (socket_.valid()) {
    std::uint8_t request[rdt::kRequestBytes];
    encode_rdt_request(rdt::kStop, 0, request);
    [[maybe_unused]] const ssize_t n = ::send(socket_.fd(), request, sizeof(request), MSG_NOSIGNAL | MSG_DONTWAIT);
  }
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  socket_.close();
}

void NetFtSensor::thread_fail(const std::string& why) {
  if (!thread_failed_) {
    thread_failed_ = true;
    thread_error_ = why;
  }
}

void NetFtSensor::run() {
  std::uint8_t packet[1500];
  while (!stop_) {
    const WaitResult w = wait_readable(socket_.fd(), 0.01);
    if (w == WaitResult::kTimeout) continue;
    const ssize_t n = w == WaitResult::kReady ? ::recv(socket_.fd(), packet, sizeof(packet), MSG_DONTWAIT) : -1;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
    const double t = now_s();
    if (n < 0) {
      // ECONNREFUSED: nothing listens at the sensor's address (an ICMP port unreachable).
      std::lock_guard<std::mutex> lock(mutex_);
      if (!thread_failed_) {
        thread_failed_ = true;
        thread_error_ = errno_message("recv");
      }
      return;
    }
    ingest(packet, static_cast<std::size_t>(n), t);
  }
}

void NetFtSensor::ingest(const std::uint8_t* packet, std::size_t size, double t) {
  std::lock_guard<std::mutex> lock(mutex_);
  const PublishOnExit<NetFtStats> publish(stats_, published_);  // on every way out
  if (size == 0 || size % rdt::kRecordBytes != 0) {
    ++stats_.malformed;
    if (!thread_failed_) {
      thread_failed_ = true;
      thread_error_ = "malformed RDT datagram of " + std::to_string(size) + " bytes (not whole 36-byte records)";
    }
    return;
  }
  for (std::size_t off = 0; off < size; off += rdt::kRecordBytes) {
    const std::uint8_t* r = packet + off;
    const std::uint32_t seq = load_be<std::uint32_t>(r);
    const std::uint32_t ft_seq = load_be<std::uint32_t>(r + 4);
    const std::uint32_t status = load_be<std::uint32_t>(r + 8);
    char text[200];
    if (have_sequence_) {
      const auto step = static_cast<std::int32_t>(seq - last_sequence_);  // wraps like the counter
      if (step <= 0) {
        const auto back = static_cast<std::uint32_t>(-static_cast<std::int64_t>(step));
        if (back >= 64) {
          // Not a late record: the stream started over.
          std::snprintf(text, sizeof(text),
                        "F/T sequence restarted: rdt_sequence went from %u back to %u (the sensor rebooted, or "
                        "another client restarted its stream)",
                        last_sequence_, seq);
          thread_fail(text);
          continue;
        }
        // Late or repeated: discarded. A late record that was counted as dropped no longer is.
        if (!((seen_mask_ >> back) & 1u)) {
          seen_mask_ |= std::uint64_t{1} << back;
          --stats_.dropped;
        }
        ++stats_.out_of_order;
        continue;
      }
      const auto ft_step = static_cast<std::int32_t>(ft_seq - last_ft_sequence_);
      if (ft_step < 0) {
        std::snprintf(text, sizeof(text),
                      "F/T sequence restarted: ft_sequence went from %u back to %u while rdt_sequence advanced "
                      "(the sensor rebooted)",
                      last_ft_sequence_, ft_seq);
        thread_fail(text);
        continue;
      }
      if (ft_step > 0) ft_advance_rx_s_ = t;
      stats_.dropped += step - 1;
      seen_mask_ = step >= 64 ? 0 : seen_mask_ << step;
    } else {
      ft_advance_rx_s_ = t;
      // The records before the first one were never owed (not counted as dropped): a late
      // one among them is out of order, and must not take a drop back that was never counted.
      seen_mask_ = ~std::uint64_t{0};
    }
    seen_mask_ |= 1u;
    have_sequence_ = true;
    last_sequence_ = seq;
    last_ft_sequence_ = ft_seq;
    stats_.last_status = status;
    if (status != 0) {
      std::snprintf(text, sizeof(text), "the sensor reports an error (status 0x%08x%s)", status,
                    (status & rdt::kStatusErrorBit) ? ", error bit 31" : "");
      thread_fail(text);
    }
    Wrench w_SS;
    for (int i = 0; i < 3; ++i) {
      w_SS.force[i] = load_be_i32(r + 12 + 4 * i) / options_.counts_per_force;
      w_SS.torque[i] = load_be_i32(r + 24 + 4 * i) / options_.counts_per_torque;
    }
    if (count_ == 0) {
      force_min_SS_ = force_max_SS_ = w_SS.force;
    } else {
      force_min_SS_ = force_min_SS_.cwiseMin(w_SS.force);
      force_max_SS_ = force_max_SS_.cwiseMax(w_SS.force);
    }
    sum_.force += w_SS.force;
    sum_.torque += w_SS.torque;
    ++count_;
    last_record_ = w_SS;
    last_rx_s_ = t;
    ++stats_.records;
  }
}

bool NetFtSensor::fail(const std::string& why) {
  if (!failed_) {
    failed_ = true;
    error_ = why;
  }
  return false;
}

bool NetFtSensor::read(FtSample& sample) {
  if (failed_) return false;
  const double now = now_s();
  std::lock_guard<std::mutex> lock(mutex_);
  if (thread_failed_) return fail(thread_error_);
  if (last_rx_s_ < 0.0) return fail("no F/T record received yet");
  if (now - last_rx_s_ > options_.stale_s) {
    char text[128];
    std::snprintf(text, sizeof(text), "stale F/T data: no record for %.1f ms (limit %.1f ms)", (now - last_rx_s_) * 1e3,
                  options_.stale_s * 1e3);
    return fail(text);
  }
  if (now - ft_advance_rx_s_ > options_.stale_s) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "frozen F/T data: ft_sequence has stayed at %u for %.1f ms while RDT records keep coming "
                  "(limit %.1f ms)",
                  last_ft_sequence_, (now - ft_advance_rx_s_) * 1e3, options_.stale_s * 1e3);
    return fail(text);
  }
  if (count_ > 0) {
    sample.wrench_SS.force = sum_.force / static_cast<double>(count_);
    sample.wrench_SS.torque = sum_.torque / static_cast<double>(count_);
    sample.force_min_SS = force_min_SS_;
    sample.force_max_SS = force_max_SS_;
  } else {
    sample.wrench_SS = last_record_;
    sample.force_min_SS = sample.force_max_SS = last_record_.force;
  }
  sample.stamp_s = last_rx_s_;
  last_read_count_ = count_;
  last_read_sequence_ = last_sequence_;
  sum_ = Wrench{};
  count_ = 0;
  return true;
}

}  // namespace hrcscan::drivers
