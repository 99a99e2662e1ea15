#include "core/drivers/haptic_udp.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstdio>

#include "core/drivers/haptic_key_file.hpp"

namespace hrcscan::drivers {

bool is_loopback_ipv4(const std::string& address) {
  try {
    return (ntohl(ipv4_endpoint(address, 0).sin_addr.s_addr) >> 24) == 127;
  } catch (const DriverError&) {
    return false;
  }
}

HapticUdpDevice::HapticUdpDevice(HapticUdpOptions options) : options_(std::move(options)) {
  if (!options_.sender_address.empty()) {
    sender_filter_ = ipv4_endpoint(options_.sender_address, 0).sin_addr.s_addr;
    if (sender_filter_ == 0) {
      throw DriverError("haptic sender_address 0.0.0.0 is not a sender: leave it empty to accept any "
                        "authenticated sender, or name one host");
    }
  }
  if (!options_.key && !is_loopback_ipv4(options_.bind_address)) {
    throw DriverError("haptic receiver on " + options_.bind_address +
                      " without a key: unauthenticated packets are accepted on a loopback address only");
  }
  socket_ = udp_bind(options_.bind_address, options_.port);
  port_ = local_port(socket_);
  error_.reserve(256);
  thread_ = std::thread([this] { run(); });
}

HapticUdpDevice::~HapticUdpDevice() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void HapticUdpDevice::run() {
  std::uint8_t data[2048];
  HapticPacket packet;
  std::string why;
  while (!stop_) {
    if (wait_readable(socket_.fd(), 0.01) != WaitResult::kReady) continue;
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    const ssize_t n =
        ::recvfrom(socket_.fd(), data, sizeof(data), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) continue;
    if (sender_filter_ != 0 && from.sin_addr.s_addr != sender_filter_) continue;
    const double t = now_s();
    std::uint64_t lost = 0;
    const HapticVerdict verdict =
        decode_haptic_datagram(data, static_cast<std::size_t>(n), options_.key ? &*options_.key : nullptr, rx_state_,
                               packet, lost, &why);
    std::lock_guard<std::mutex> lock(mutex_);
    const PublishOnExit<HapticUdpCounts> publish(stats_, published_);  // on every way out of this datagram
    switch (verdict) {
      case HapticVerdict::kAccepted:
        stats_.lost += static_cast<long>(lost);
        break;
      case HapticVerdict::kNewSession:
      case HapticVerdict::kRestart:
        ++stats_.restarts;
        break;
      case HapticVerdict::kMalformed:
      case HapticVerdict::kNoKey:
        ++stats_.malformed;
        stats_.last_malformed = why;
        break;
      case HapticVerdict::kUnauthenticated: ++stats_.unauthenticated; break;
      case HapticVerdict::kTruncated: ++stats_.truncated; break;
      case HapticVerdict::kBadMac: ++stats_.bad_mac; break;
      case HapticVerdict::kReplayed: ++stats_.replayed; break;
      case HapticVerdict::kOutOfOrder: ++stats_.out_of_order; break;
      case HapticVerdict::kSessionRefused: ++stats_.session_refused; break;
    }
    if (verdict != HapticVerdict::kAccepted && verdict != HapticVerdict::kNewSession &&
        verdict != HapticVerdict::kRestart) {
      stats_.last_rejected = why;
      continue;
    }
    latest_ = packet;
    last_rx_s_ = t;
    ++stats_.packets;
  }
}

void HapticUdpDevice::wait_for_first() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.start_timeout_s);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stats_.packets > 0) return;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      const HapticUdpStats s = stats();
      std::string why;
      if (s.rejected() > 0) {
        why = "; " + std::to_string(s.rejected()) + " rejected, the last: " + s.last_rejected;
      } else if (s.malformed > 0) {
        why = "; " + std::to_string(s.malformed) + " malformed, the last: " + s.last_malformed;
      }
      throw DriverError("no haptic packet accepted on " + options_.bind_address + ":" + std::to_string(port_) +
                        " within " + std::to_string(options_.start_timeout_s) + " s" + why);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

bool HapticUdpDevice::fail(const std::string& why) {
  if (!failed_) {
    failed_ = true;
    error_ = why;
  }
  return false;
}

bool HapticUdpDevice::read(HapticReading& reading) {
  if (failed_) return false;
  const double now = now_s();
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_rx_s_ < 0.0) return fail("no haptic packet received yet");
  if (now - last_rx_s_ > options_.stale_s) {
    char text[128];
    std::snprintf(text, sizeof(text), "silent: no packet for %.1f ms (limit %.1f ms)",
                  (now - last_rx_s_) * 1e3, options_.stale_s * 1e3);
    return fail(text);
  }
  reading.sample = latest_.sample;
  reading.stamp_s = last_rx_s_;
  return true;
}

HapticUdpStats HapticUdpDevice::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

HapticUdpSender::HapticUdpSender(const std::string& address, std::uint16_t port, std::optional<HapticKey> key)
    : key_(key) {
  if (key_) session_id_ = random_haptic_session_id();
  const sockaddr_in dest = ipv4_endpoint(address, port);
  socket_ = Socket(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (!socket_.valid()) throw DriverError(errno_message("socket"));
  if (::connect(socket_.fd(), reinterpret_cast<const sockaddr*>(&dest), sizeof(dest)) != 0) {
    throw DriverError(errno_message(("connect to " + endpoint_string(dest)).c_str()));
  }
}

bool HapticUdpSender::send(const HapticSample& sample, double time_s, std::uint32_t buttons, std::string& error) {
  HapticPacket packet;
  packet.sequence = sequence_;
  packet.time_s = time_s;
  packet.sample = sample;
  packet.buttons = buttons;
  packet.session_id = session_id_;
  std::uint8_t data[haptic_packet::kV2Bytes];
  std::size_t size = haptic_packet::kBytes;
  if (key_) {
    encode_haptic_packet_v2(packet, *key_, data);
    size = haptic_packet::kV2Bytes;
  } else {
    encode_haptic_packet(packet, data);
  }
  const ssize_t n = ::send(socket_.fd(), data, size, MSG_NOSIGNAL);
  if (n != static_cast<ssize_t>(size)) {
    // ECONNREFUSED only reports that nobody listened to an earlier packet: not fatal for a sender.
    if (n < 0 && errno == ECONNREFUSED) {
      ++sequence_;
      return true;
    }
    error = errno_message("haptic send");
    return false;
  }
  ++sequence_;
  return true;
}

}  // namespace hrcscan::drivers
