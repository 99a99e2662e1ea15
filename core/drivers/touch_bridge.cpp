// hrcscan_touch_bridge: streams a Geomagic Touch / Touch X (OpenHaptics HDAPI)
// as hrcscan haptic UDP packets (HAPTIC_PACKET.md) at the servo-loop rate,
// 1 kHz by default. Built only where OpenHaptics' HD/hd.h is found.
//
//   hrcscan_touch_bridge --address 127.0.0.1 --port 49200 [--device "Default Device"] [--rate 1000]
//
// HD_CURRENT_TRANSFORM is the stylus pose in the device base frame (TB),
// column-major, position in millimetres; it is sent as p_TB in metres and
// R_TB_TT as a quaternion. Button 1 (the front/dark-grey button) is the clutch.

#include <HD/hd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "core/drivers/haptic_udp.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct BridgeState {
  hrcscan::drivers::HapticUdpSender* sender = nullptr;
  std::chrono::steady_clock::time_point epoch;
  std::atomic<long> sent{0};
  std::atomic<long> send_errors{0};
  std::atomic<bool> device_error{false};
};

HDCallbackCode HDCALLBACK servo_callback(void* user) {
  auto* state = static_cast<BridgeState*>(user);
  hdBeginFrame(hdGetCurrentDevice());
  HDdouble m[16];
  HDint buttons = 0;
  hdGetDoublev(HD_CURRENT_TRANSFORM, m);
  hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
  hdEndFrame(hdGetCurrentDevice());
  if (HD_DEVICE_ERROR(hdGetError())) {
    state->device_error = true;
    return HD_CALLBACK_DONE;
  }
  hrcscan::HapticSample sample;
  hrcscan::Mat3 R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = m[c * 4 + r];  // column-major
  }
  sample.p_TB = hrcscan::Vec3(m[12], m[13], m[14]) * 1e-3;
  sample.q_TB_TT = hrcscan::Quat(R).normalized();
  sample.button = (buttons & HD_DEVICE_BUTTON_1) != 0;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - state->epoch).count();
  std::string error;
  if (state->sender->send(sample, t, static_cast<std::uint32_t>(buttons), error)) {
    ++state->sent;
  } else {
    ++state->send_errors;
  }
  return HD_CALLBACK_CONTINUE;
}

// A whole decimal number in [lo, hi], or false (atoi would take "49200abc").
bool parse_int(const char* text, int lo, int hi, int& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

void usage() {
  std::fprintf(stderr,
               "usage: hrcscan_touch_bridge --address A.B.C.D --port N [--device NAME] [--rate HZ]\n"
               "streams a Touch / Touch X as hrcscan haptic UDP packets (core/drivers/HAPTIC_PACKET.md)\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string address = "127.0.0.1";
  int port = 49200;
  std::string device;
  int rate = 1000;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--address" && has_value) {
      address = argv[++i];
    } else if (arg == "--port" && has_value) {
      if (!parse_int(argv[++i], 1, 65535, port)) {
        usage();
        return 2;
      }
    } else if (arg == "--device" && has_value) {
      device = argv[++i];
    } else if (arg == "--rate" && has_value) {
      if (!parse_int(argv[++i], 100, 2000, rate)) {
        usage();
        return 2;
      }
    } else {
      usage();
      return 2;
    }
  }
  try {
    hrcscan::drivers::HapticUdpSender sender(address, static_cast<std::uint16_t>(port));
    BridgeState state;
    state.sender = &sender;
    state.epoch = std::chrono::steady_clock::now();

    // Ctrl-C from here on stops through the shutdown below (hdDisableDevice).
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    HHD hd = hdInitDevice(device.empty() ? HD_DEFAULT_DEVICE : device.c_str());
    HDErrorInfo error = hdGetError();
    if (HD_DEVICE_ERROR(error)) {
      std::fprintf(stderr, "hrcscan_touch_bridge: cannot open the haptic device '%s': %s (HD error 0x%x)\n",
                   device.empty() ? "default" : device.c_str(), hdGetErrorString(error.errorCode),
                   static_cast<unsigned>(error.errorCode));
      return 1;
    }
    hdMakeCurrentDevice(hd);
    hdSetSchedulerRate(static_cast<HDulong>(rate));
    const HDSchedulerHandle handle = hdScheduleAsynchronous(servo_callback, &state, HD_MAX_SCHEDULER_PRIORITY);
    hdStartScheduler();
    error = hdGetError();
    if (HD_DEVICE_ERROR(error)) {
      std::fprintf(stderr, "hrcscan_touch_bridge: cannot start the scheduler: %s (HD error 0x%x)\n",
                   hdGetErrorString(error.errorCode), static_cast<unsigned>(error.errorCode));
      hdDisableDevice(hd);
      return 1;
    }
    std::fprintf(stderr, "hrcscan_touch_bridge: streaming to %s:%d at %d Hz (Ctrl-C stops)\n", address.c_str(), port,
                 rate);
    // React to Ctrl-C or a device error within 50 ms; report once a second.
    long last = 0;
    int ticks = 0;
    while (!g_stop && !state.device_error) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (++ticks % 20 != 0) continue;
      const long sent = state.sent.load();
      std::fprintf(stderr, "\rsent %ld packets (%ld/s), %ld send errors   ", sent, sent - last, state.send_errors.load());
      last = sent;
    }
    hdStopScheduler();
    hdUnschedule(handle);
    hdDisableDevice(hd);
    std::fprintf(stderr, "\n");
    if (state.device_error) {
      std::fprintf(stderr, "hrcscan_touch_bridge: the haptic device reported an error\n");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrcscan_touch_bridge: %s\n", e.what());
    return 1;
  }
}
