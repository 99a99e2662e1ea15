#include "core/drivers/haptic_udp.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/drivers/haptic_key_file.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::drivers {

bool is_loopback_ipv4(const std::string& address) {
  try {
    return (ntohl(ipv4_endpoint(address, 0).sin_addr.s_addr) >> 24) == 127;
  } catch (const DriverError&) {
    return false;
  }
}

void HapticUdpOptions::validate(const std::string& where) const {
  const auto require_ipv4 = [&where](const char* key, const std::string& address) {
    try {
      (void)ipv4_endpoint(address, 0);
    } catch (const DriverError&) {
      throw InputError(where, std::string(key) + ": expected a numeric IPv4 address, got '" + address + "'");
    }
  };
  require_ipv4("haptic.bind_address", bind_address);
  if (!sender_address.empty()) require_ipv4("haptic.sender_address", sender_address);  // "": any sender
  if (!(std::isfinite(stale_s) && stale_s > 0.0))
    throw InputError(where, "haptic.stale_s: expected a silence limit > 0 s, got " + std::to_string(stale_s));
  if (!(std::isfinite(start_timeout_s) && start_timeout_s > 0.0))
    throw InputError(where, "haptic.start_timeout_s: expected a timeout > 0 s, got " + std::to_string(start_timeout_s));
}

HapticUdpDevice::HapticUdpDevice(HapticUdpOptions options) : options_(std::move(options)) {
  options_.validate("haptic device");
  if (!options_.sender_address.empty()) {
    sender_filter_ = ipv4_endpoint(options_.sender_address, 0).sin_addr.s_addr;
    if (sender_filter_ == 0) {
      throw DriverError(
          "haptic sender_address 0.0.0.0 is not a sender: leave it empty to accept any "
          "authenticated sender, or name one host");
    }
  }
  if (!options_.key && !is_loopback_ipv4(options_.bind_address)) {
    throw DriverError("haptic receiver on " + options_.bind_address +
                      " without a key: unauthenticated packets are accepted on a loopback address only");
  }
  if (options_.key) mac_key_ = HapticMacKey(*options_.key);
  socket_ = udp_bind(options_.bind_address, options_.port);
  port_ = local_port(socket_);
  error_.reserve(256);
  thread_ = std::thread([this] { run(); });
}

HapticUdpDevice::~HapticUdpDevice() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

namespace {

/// a + b, held at LONG_MAX (a sequence jump ahead can skip up to 2^64 numbers).
long saturating_add(long a, std::uint64_t b) {
  const auto room = static_cast<std::uint64_t>(std::numeric_limits<long>::max() - a);
  return b >= room ? std::numeric_limits<long>::max() : a + static_cast<long>(b);
}

}  // namespace

void HapticUdpDevice::run() {
  std::uint8_t data[2048];
  HapticPacket packet;
  HapticReceiverState state;
  HapticUdpCounts counts;
  Latest latest;
  Dropped dropped;
  const HapticMacKey* key = options_.key ? &mac_key_ : nullptr;
  while (!stop_) {
    if (wait_readable(socket_.fd(), 0.01) != WaitResult::kReady) continue;
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    const ssize_t n =
        ::recvfrom(socket_.fd(), data, sizeof(data), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) continue;
    if (sender_filter_ != 0 && from.sin_addr.s_addr != sender_filter_) continue;
    const double t = now_s();
    const double now_unix = haptic_unix_time_s();
    // The control loop has read the device: no new session from now on.
    state.session_locked = session_locked_.load(std::memory_order_acquire);
    const HapticReceiverState before = state;
    std::uint64_t lost = 0;
    const auto size = static_cast<std::size_t>(n);
    const HapticVerdict verdict = decode_haptic_datagram(data, size, key, state, now_unix, packet, lost);
    bool taken = false;
    switch (verdict) {
      case HapticVerdict::kAccepted:
        counts.lost = saturating_add(counts.lost, lost);
        taken = true;
        break;
      case HapticVerdict::kNewSession:
      case HapticVerdict::kRestart:
        ++counts.restarts;
        ++latest.stream;
        taken = true;
        break;
      case HapticVerdict::kMalformed:
      case HapticVerdict::kNoKey:
        ++counts.malformed;
        break;
      case HapticVerdict::kUnauthenticated:
        ++counts.unauthenticated;
        break;
      case HapticVerdict::kTruncated:
        ++counts.truncated;
        break;
      case HapticVerdict::kBadMac:
        ++counts.bad_mac;
        break;
      case HapticVerdict::kReplayed:
        ++counts.replayed;
        break;
      case HapticVerdict::kOutOfOrder:
        ++counts.out_of_order;
        break;
      case HapticVerdict::kSessionRefused:
        ++counts.session_refused;
        break;
    }
    if (taken) {
      ++counts.packets;
      for (int i = 0; i < 3; ++i) latest.p_TB[i] = packet.sample.p_TB[i];
      const Quat& q = packet.sample.q_TB_TT;
      latest.q_TB_TT[0] = q.w();
      latest.q_TB_TT[1] = q.x();
      latest.q_TB_TT[2] = q.y();
      latest.q_TB_TT[3] = q.z();
      latest.button = packet.sample.button;
      latest.rx_s = t;
      latest_.store(latest);
    } else {
      // Kept to say why, later (stats()): a copy, no text made here.
      dropped.size = size;
      std::memcpy(dropped.bytes, data, std::min(size, Dropped::kKeptBytes));
      dropped.state = before;
      dropped.now_unix_s = now_unix;
      last_rejected_.store(dropped);
      if (verdict == HapticVerdict::kMalformed || verdict == HapticVerdict::kNoKey) last_malformed_.store(dropped);
    }
    published_.store(counts);
  }
}

std::string HapticUdpDevice::reason(const Dropped& dropped) const {
  if (dropped.size == 0) return "";
  std::vector<std::uint8_t> bytes(dropped.size, 0);  // bytes past kKeptBytes are never read
  std::memcpy(bytes.data(), dropped.bytes, std::min(dropped.size, Dropped::kKeptBytes));
  HapticReceiverState state = dropped.state;
  HapticPacket packet;
  std::uint64_t lost = 0;
  std::string why;
  decode_haptic_datagram(bytes.data(), bytes.size(), options_.key ? &mac_key_ : nullptr, state, dropped.now_unix_s,
                         packet, lost, &why);
  return why;
}

void HapticUdpDevice::wait_for_first() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.start_timeout_s);
  for (;;) {
    if (counts().packets > 0) return;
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
  if (!read_once_) session_locked_.store(true, std::memory_order_release);  // the run has started
  const double now = now_s();
  const Latest latest = latest_.load();
  if (latest.rx_s < 0.0) return fail("no haptic packet received yet");
  if (!read_once_) {
    read_once_ = true;
    stream_ = latest.stream;
  } else if (latest.stream != stream_) {
    // Only a session adopted in the instant of the first read() can get here (the lock
    // refuses any later one): the arm never follows it.
    return fail("a second haptic session appeared after the run started (refused)");
  }
  if (now - latest.rx_s > options_.stale_s) {
    char text[128];
    std::snprintf(text, sizeof(text), "silent: no packet for %.1f ms (limit %.1f ms)", (now - latest.rx_s) * 1e3,
                  options_.stale_s * 1e3);
    return fail(text);
  }
  reading.sample.p_TB = Vec3(latest.p_TB[0], latest.p_TB[1], latest.p_TB[2]);
  reading.sample.q_TB_TT = Quat(latest.q_TB_TT[0], latest.q_TB_TT[1], latest.q_TB_TT[2], latest.q_TB_TT[3]);
  reading.sample.button = latest.button;
  reading.stamp_s = latest.rx_s;
  return true;
}

HapticUdpStats HapticUdpDevice::stats() const {
  HapticUdpStats s;
  static_cast<HapticUdpCounts&>(s) = published_.load();
  s.last_rejected = reason(last_rejected_.load());
  s.last_malformed = reason(last_malformed_.load());
  return s;
}

HapticUdpSender::HapticUdpSender(const std::string& address, std::uint16_t port, std::optional<HapticKey> key)
    : key_(key ? std::optional<HapticMacKey>(HapticMacKey(*key)) : std::nullopt) {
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
    packet.time_s = haptic_unix_time_s();  // what a receiver checks a new session against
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
