#include "tests/emulator/netft_emulator.hpp"

#include <sys/socket.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/netft_sensor.hpp"

namespace hrcscan::emulator {

NetFtEmulator::NetFtEmulator(NetFtEmulatorOptions options) : options_(std::move(options)) {
  socket_ = drivers::udp_bind("127.0.0.1", options_.port);
  port_ = drivers::local_port(socket_);
  start_ = Clock::now();
  ft_offset_ =
      static_cast<std::int64_t>(options_.first_ft_sequence) - static_cast<std::int64_t>(options_.first_sequence);
  if (options_.serve_config) {
    config_listener_ = drivers::tcp_listen("127.0.0.1", options_.config_port);
    config_port_ = drivers::local_port(config_listener_);
    config_thread_ = std::thread([this] { config_loop(); });
  }
  thread_ = std::thread([this] { loop(); });
}

NetFtEmulator::~NetFtEmulator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (config_thread_.joinable()) config_thread_.join();
}

void NetFtEmulator::freeze_data() {
  std::lock_guard<std::mutex> lock(mutex_);
  frozen_ = true;
  fault_time_ = Clock::now();
}

void NetFtEmulator::restart_sequence() {
  std::lock_guard<std::mutex> lock(mutex_);
  restart_ = true;
  fault_time_ = Clock::now();
}

void NetFtEmulator::set_status(std::uint32_t status) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = status;
  fault_time_ = Clock::now();
}

std::optional<NetFtEmulator::Clock::time_point> NetFtEmulator::fault_time() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fault_time_;
}

void NetFtEmulator::config_loop() {
  const double cpf =
      options_.config_counts_per_force > 0.0 ? options_.config_counts_per_force : options_.counts_per_force;
  const double cpt =
      options_.config_counts_per_torque > 0.0 ? options_.config_counts_per_torque : options_.counts_per_torque;
  char body[512];
  std::snprintf(body, sizeof(body),
                "<?xml version=\"1.0\" encoding=\"utf-8\"?>\r\n<netft>\r\n<setcfgsel>0</setcfgsel>\r\n"
                "<cfgnam>hrcscan emulator</cfgnam>\r\n<scfgfu>N</scfgfu>\r\n<scfgtu>Nm</scfgtu>\r\n"
                "<cfgcpf>%.9g</cfgcpf>\r\n<cfgcpt>%.9g</cfgcpt>\r\n<comrdtrate>%.0f</comrdtrate>\r\n</netft>\r\n",
                cpf, cpt, options_.rate_hz);
  const std::string reply =
      !options_.config_reply.empty()
          ? options_.config_reply
          : "HTTP/1.0 200 OK\r\nContent-Type: text/xml\r\nContent-Length: " + std::to_string(std::strlen(body)) +
                "\r\n\r\n" + body;
  while (!stop_) {
    if (drivers::wait_readable(config_listener_.fd(), 0.01) != drivers::WaitResult::kReady) continue;
    drivers::Socket client(::accept4(config_listener_.fd(), nullptr, nullptr, SOCK_CLOEXEC));
    if (!client.valid()) continue;
    // Read the request up to its blank line (or give up after 0.5 s), answer, close.
    std::string request;
    char chunk[1024];
    const auto deadline = Clock::now() + std::chrono::milliseconds(500);
    while (request.find("\r\n\r\n") == std::string::npos && Clock::now() < deadline && !stop_) {
      if (drivers::wait_readable(client.fd(), 0.01) != drivers::WaitResult::kReady) continue;
      const ssize_t n = ::recv(client.fd(), chunk, sizeof(chunk), MSG_DONTWAIT);
      if (n <= 0) break;
      request.append(chunk, static_cast<std::size_t>(n));
    }
    std::string error;
    if (request.rfind("GET /netftapi2.xml ", 0) == 0) {
      drivers::send_all(client.fd(), reply.data(), reply.size(), 0.5, error);
    } else {
      const std::string missing = "HTTP/1.0 404 Not Found\r\nContent-Length: 0\r\n\r\n";
      drivers::send_all(client.fd(), missing.data(), missing.size(), 0.5, error);
    }
    ++config_requests_;
    client.shutdown();
  }
}

void NetFtEmulator::silence_for(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  silence_start_ = now;
  silence_until_s_ = std::chrono::duration<double>(now - start_).count() + seconds;
}

void NetFtEmulator::drop_next(int records) {
  std::lock_guard<std::mutex> lock(mutex_);
  drop_ += records;
}

void NetFtEmulator::swap_next_pair() {
  std::lock_guard<std::mutex> lock(mutex_);
  swap_ = true;
}

std::optional<NetFtEmulator::Clock::time_point> NetFtEmulator::silence_start() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return silence_start_;
}

void NetFtEmulator::publish(const Wrench& w, int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!streaming_) return;
  if (manual_sequence_ == 0) manual_sequence_ = options_.first_sequence;
  for (int i = 0; i < n; ++i) send_wrench(manual_sequence_++, w);
}

void NetFtEmulator::send_record(std::uint32_t sequence) {
  const double t = static_cast<double>(sequence - options_.first_sequence) / options_.rate_hz;
  send_wrench(sequence, options_.wrench(t));
}

void NetFtEmulator::send_wrench(std::uint32_t sequence, const Wrench& w) {
  if (bias_pending_) {
    bias_ = w;
    bias_pending_ = false;
  }
  // ft_sequence: the internal rate equals the RDT rate here. Frozen: the same sample again and again.
  if (!frozen_) {
    frozen_ft_ = static_cast<std::uint32_t>(static_cast<std::int64_t>(sequence) + ft_offset_);
    frozen_wrench_ = w;
  }
  const Wrench& out = frozen_ ? frozen_wrench_ : w;
  std::uint8_t record[drivers::rdt::kRecordBytes];
  drivers::store_be<std::uint32_t>(record, sequence);
  drivers::store_be<std::uint32_t>(record + 4, frozen_ft_);
  drivers::store_be<std::uint32_t>(record + 8, status_);  // 0: healthy
  for (int i = 0; i < 3; ++i) {
    const double f = (out.force[i] - bias_.force[i]) * options_.counts_per_force;
    const double m = (out.torque[i] - bias_.torque[i]) * options_.counts_per_torque;
    drivers::store_be_i32(record + 12 + 4 * i, static_cast<std::int32_t>(std::lround(f)));
    drivers::store_be_i32(record + 24 + 4 * i, static_cast<std::int32_t>(std::lround(m)));
  }
  ::sendto(socket_.fd(), record, sizeof(record), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&client_),
           sizeof(client_));
  ++records_sent_;
}

void NetFtEmulator::loop() {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.rate_hz));
  std::uint32_t sequence = options_.first_sequence;
  auto next = Clock::now();
  bool have_held = false;
  std::uint32_t held = 0;
  while (!stop_) {
    // Requests: 8 bytes, 0x1234, command, sample count.
    while (drivers::wait_readable(socket_.fd(), 0.0) == drivers::WaitResult::kReady) {
      std::uint8_t request[64];
      sockaddr_in from{};
      socklen_t len = sizeof(from);
      const ssize_t n =
          ::recvfrom(socket_.fd(), request, sizeof(request), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
      if (n != static_cast<ssize_t>(drivers::rdt::kRequestBytes)) break;
      if (drivers::load_be<std::uint16_t>(request) != drivers::rdt::kHeader) continue;
      const std::uint16_t command = drivers::load_be<std::uint16_t>(request + 2);
      std::lock_guard<std::mutex> lock(mutex_);
      if (command == drivers::rdt::kStartRealTime) {
        client_ = from;
        if (!streaming_) next = Clock::now();
        streaming_ = true;
        ++start_requests_;
      } else if (command == drivers::rdt::kStop) {
        streaming_ = false;
        ++stop_requests_;
      } else if (command == drivers::rdt::kSoftwareBias) {
        bias_pending_ = true;
        ++bias_requests_;
      }
    }
    if (!streaming_ || !options_.periodic) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    std::this_thread::sleep_until(next);
    const auto now = Clock::now();
    // Records due by now, at most 20 at once (a starved thread catches up in a short burst).
    int due = 0;
    while (next <= now && due < 20) {
      next += period;
      ++due;
    }
    if (next <= now) next = now + period;
    std::lock_guard<std::mutex> lock(mutex_);
    const double now_s = std::chrono::duration<double>(now - start_).count();
    if (restart_) {
      // A reboot: both counters start over (rdt_sequence at 1, ft_sequence at 0).
      restart_ = false;
      ft_offset_ = -1;
      sequence = 1;
    }
    for (int k = 0; k < due; ++k, ++sequence) {
      if (now_s < silence_until_s_) continue;
      if (drop_ > 0) {
        --drop_;
        continue;
      }
      if (swap_ && !have_held) {
        held = sequence;
        have_held = true;
        continue;
      }
      send_record(sequence);
      if (have_held) {
        send_record(held);
        have_held = false;
        swap_ = false;
      }
    }
  }
}

}  // namespace hrcscan::emulator
