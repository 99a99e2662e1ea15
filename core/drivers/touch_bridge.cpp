// hrcscan_touch_bridge: streams a Geomagic Touch / Touch X (OpenHaptics HDAPI)
// as hrcscan haptic UDP packets (HAPTIC_PACKET.md) at the servo-loop rate,
// 1 kHz by default. Built only where OpenHaptics' HD/hd.h is found.
//
//   hrcscan_touch_bridge --address 127.0.0.1 --port 49200 [--key-file KEY] [--device "Default Device"] [--rate 1000]
//
// With --key-file (required for a non-loopback --address) it sends version 2,
// signed, under a random session id; without, version 1. The servo callback
// only reads the device and copies the sample into HapticSendThread's ring;
// that thread signs and sends. Each frame checks hdCheckCalibration: a device
// that is not calibrated sends nothing and the bridge exits 1 naming it.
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
#include <optional>
#include <string>
#include <thread>

#include "core/drivers/haptic_key_file.hpp"
#include "core/drivers/haptic_send_thread.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/io/input_error.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct BridgeState {
  hrcscan::drivers::HapticSendThread* sending = nullptr;
  std::chrono::steady_clock::time_point epoch;
  std::atomic<bool> device_error{false};
  std::atomic<unsigned> calibration{HD_CALIBRATION_OK};  ///< the first status that was not OK
};

const char* calibration_text(unsigned status) {
  switch (status) {
    case HD_CALIBRATION_NEEDS_UPDATE:
      return "needs an update (HD_CALIBRATION_NEEDS_UPDATE): put the stylus in the inkwell, or run the "
             "device's diagnostic / calibration tool";
    case HD_CALIBRATION_NEEDS_MANUAL_INPUT:
      return "needs manual input (HD_CALIBRATION_NEEDS_MANUAL_INPUT): calibrate it with the device's "
             "calibration tool";
    default:
      return "reports an unknown calibration status";
  }
}

// The servo loop: read the device, check its calibration, copy the sample into the
// send thread's ring. No socket, no lock, no allocation here.
HDCallbackCode HDCALLBACK servo_callback(void* user) {
  auto* state = static_cast<BridgeState*>(user);
  hdBeginFrame(hdGetCurrentDevice());
  const HDenum calibration = hdCheckCalibration();
  HDdouble m[16];
  HDint buttons = 0;
  hdGetDoublev(HD_CURRENT_TRANSFORM, m);
  hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
  hdEndFrame(hdGetCurrentDevice());
  if (HD_DEVICE_ERROR(hdGetError())) {
    state->device_error = true;
    return HD_CALLBACK_DONE;
  }
  if (calibration != HD_CALIBRATION_OK) {  // an uncalibrated pose is not sent
    state->calibration = static_cast<unsigned>(calibration);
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
  state->sending->post(sample, t, static_cast<std::uint32_t>(buttons));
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
               "usage: hrcscan_touch_bridge --address A.B.C.D --port N [--key-file KEY] [--device NAME] [--rate HZ]\n"
               "streams a Touch / Touch X as hrcscan haptic UDP packets (core/drivers/HAPTIC_PACKET.md);\n"
               "--key-file (from `hrcscan keygen`) signs them (version 2): required unless --address is loopback\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string address = "127.0.0.1";
  int port = 49200;
  std::string device;
  std::string key_file;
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
    } else if (arg == "--key-file" && has_value) {
      key_file = argv[++i];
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
  std::optional<hrcscan::drivers::HapticKey> key;
  if (!key_file.empty()) {
    try {
      key = hrcscan::drivers::load_haptic_key_file(key_file);
    } catch (const hrcscan::InputError& e) {
      std::fprintf(stderr, "hrcscan_touch_bridge: %s\n", e.what());
      return 2;
    }
  } else if (!hrcscan::drivers::is_loopback_ipv4(address) &&
             address.find_first_not_of("0123456789.") == std::string::npos) {
    std::fprintf(stderr,
                 "hrcscan_touch_bridge: --address %s is not a loopback address: pass --key-file "
                 "(hrcscan keygen) so that the packets are signed\n",
                 address.c_str());
    return 2;
  }
  try {
    hrcscan::drivers::HapticUdpSender sender(address, static_cast<std::uint16_t>(port), key);
    hrcscan::drivers::HapticSendThread sending(sender);
    BridgeState state;
    state.sending = &sending;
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
    std::fprintf(stderr, "hrcscan_touch_bridge: streaming to %s:%d at %d Hz, %s (Ctrl-C stops)\n", address.c_str(),
                 port, rate, key ? "version 2, signed" : "version 1, unsigned");
    // React to Ctrl-C, a device error or a lost calibration within 50 ms; report once a second.
    long last = 0;
    int ticks = 0;
    while (!g_stop && !state.device_error && state.calibration == HD_CALIBRATION_OK) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (++ticks % 20 != 0) continue;
      const long sent = sending.sent();
      std::fprintf(stderr, "\rsent %ld packets (%ld/s), %ld send errors, %ld dropped (sender behind)   ", sent,
                   sent - last, sending.send_errors(), sending.dropped());
      last = sent;
    }
    hdStopScheduler();
    hdUnschedule(handle);
    hdDisableDevice(hd);
    sending.stop();  // the producer has stopped: send what is queued
    if (ticks >= 20) std::fprintf(stderr, "\n");
    if (state.calibration != HD_CALIBRATION_OK) {
      std::fprintf(stderr,
                   "hrcscan_touch_bridge: the haptic device is not calibrated: it %s; nothing sent from then on\n",
                   calibration_text(state.calibration));
      return 1;
    }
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
