// The fake HDAPI device and scheduler behind tests/emulator/fake_openhaptics/HD/hd.h
// (the script, the frame and error rules and the environment are documented there).
// Test-only: it lets the real core/drivers/touch_bridge.cpp run without OpenHaptics.

#include <HD/hd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
constexpr HHD kDevice = 1;

// --- the script (keep in step with hd.h's header comment and the test) ---

void script_transform(double t, HDdouble m[16]) {
  const double a[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
  const double th = 0.7 * t;
  const double c = std::cos(th), s = std::sin(th), v = 1.0 - c;
  const double R[3][3] = {{c + a[0] * a[0] * v, a[0] * a[1] * v - a[2] * s, a[0] * a[2] * v + a[1] * s},
                          {a[1] * a[0] * v + a[2] * s, c + a[1] * a[1] * v, a[1] * a[2] * v - a[0] * s},
                          {a[2] * a[0] * v - a[1] * s, a[2] * a[1] * v + a[0] * s, c + a[2] * a[2] * v}};
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) m[col * 4 + row] = R[row][col];  // column-major
    m[col * 4 + 3] = 0.0;
  }
  m[12] = 10.0 * std::sin(2.0 * std::numbers::pi * t);  // mm
  m[13] = 20.0;
  m[14] = -30.0 * t;
  m[15] = 1.0;
}

HDint script_buttons(double t) {
  const long window = static_cast<long>(std::floor(t / 0.1));
  return (window % 2 != 0) ? HD_DEVICE_BUTTON_1 : 0;
}

// --- errors: one stack per thread ---

thread_local std::vector<HDErrorInfo> t_errors;

void push_error(HDerror code, HHD hd, int internal = 0) {
  HDErrorInfo e;
  e.errorCode = code;
  e.internalErrorCode = internal;
  e.hHD = hd;
  t_errors.push_back(e);
}

// --- the device and its scheduler ---

struct Entry {
  HDSchedulerHandle handle;
  HDSchedulerCallback callback;
  void* user;
  HDushort priority;
};

struct FakeDevice {
  std::mutex state_mutex;  // the fields down to `frame_buttons`
  bool initialized = false;
  HHD current = HD_INVALID_HANDLE;
  Clock::time_point epoch;
  long error_after = -1;
  HDenum calibration = HD_CALIBRATION_OK;
  long frames_completed = 0;
  bool in_frame = false;
  HDdouble frame_transform[16] = {};
  HDint frame_buttons = 0;

  std::recursive_mutex tick_mutex;  // held while callbacks run; guards `entries` and `next_handle`
  std::vector<Entry> entries;
  HDSchedulerHandle next_handle = 1;

  std::mutex control_mutex;  // start / stop
  std::thread thread;
  std::atomic<bool> stop{false};
  std::atomic<HDulong> rate{1000};
};

FakeDevice& dev() {
  static FakeDevice* d = new FakeDevice;  // never destroyed: no teardown order at exit
  return *d;
}

bool valid_device(FakeDevice& d, HHD hd) {
  std::lock_guard<std::mutex> lock(d.state_mutex);
  return d.initialized && hd == kDevice;
}

bool env_set(const char* name, std::string& value) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return false;
  value = v;
  return true;
}

void run_tick(FakeDevice& d) {
  std::lock_guard<std::recursive_mutex> lock(d.tick_mutex);
  const std::vector<Entry> snapshot = d.entries;
  for (const Entry& e : snapshot) {
    const auto still = [&] {
      return std::any_of(d.entries.begin(), d.entries.end(), [&](const Entry& x) { return x.handle == e.handle; });
    };
    if (!still()) continue;  // unscheduled by an earlier callback of this tick
    if (e.callback(e.user) == HD_CALLBACK_DONE) {
      std::erase_if(d.entries, [&](const Entry& x) { return x.handle == e.handle; });
    }
  }
}

void scheduler_loop(FakeDevice& d) {
  auto next = Clock::now();
  while (!d.stop.load()) {
    run_tick(d);
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / double(d.rate.load())));
    next += period;
    const auto now = Clock::now();
    if (now > next + 20 * period) next = now;  // far behind (a loaded machine): skip ticks, no long burst
    std::this_thread::sleep_until(next);
  }
}

void stop_scheduler(FakeDevice& d) {
  std::lock_guard<std::mutex> lock(d.control_mutex);
  if (!d.thread.joinable()) return;
  if (d.thread.get_id() == std::this_thread::get_id()) {
    push_error(HD_INVALID_OPERATION, kDevice);  // from a callback: cannot join itself
    return;
  }
  d.stop = true;
  d.thread.join();
}

}  // namespace

extern "C" {

HHD hdInitDevice(HDstring pConfigName) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  if (d.initialized) {
    push_error(HD_DEVICE_ALREADY_INITIATED, HD_INVALID_HANDLE);
    return HD_INVALID_HANDLE;
  }
  std::string value;
  if (env_set("HRCSCAN_FAKE_HD_FAIL_INIT", value) && value != "0") {
    push_error(HD_DEVICE_FAULT, HD_INVALID_HANDLE, 1);
    return HD_INVALID_HANDLE;
  }
  if (pConfigName != nullptr && *pConfigName != '\0' && std::strcmp(pConfigName, "Default Device") != 0) {
    push_error(HD_DEVICE_FAULT, HD_INVALID_HANDLE, 2);  // no device of that name
    return HD_INVALID_HANDLE;
  }
  d.error_after = -1;
  if (env_set("HRCSCAN_FAKE_HD_ERROR_AFTER", value)) {
    char* end = nullptr;
    const long n = std::strtol(value.c_str(), &end, 10);
    if (end != value.c_str() && *end == '\0' && n >= 0) d.error_after = n;
  }
  d.calibration = HD_CALIBRATION_OK;
  if (env_set("HRCSCAN_FAKE_HD_CALIBRATION", value)) {
    if (value == "update") d.calibration = HD_CALIBRATION_NEEDS_UPDATE;
    if (value == "manual") d.calibration = HD_CALIBRATION_NEEDS_MANUAL_INPUT;
  }
  d.epoch = Clock::now();
  if (env_set("HRCSCAN_FAKE_HD_EPOCH_NS", value)) {
    char* end = nullptr;
    const long long ns = std::strtoll(value.c_str(), &end, 10);
    if (end != value.c_str() && *end == '\0') {
      d.epoch = Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds(ns)));
    }
  }
  d.frames_completed = 0;
  d.in_frame = false;
  d.initialized = true;
  d.current = kDevice;
  return kDevice;
}

HDErrorInfo hdGetError(void) {
  if (t_errors.empty()) {
    HDErrorInfo ok;
    ok.errorCode = HD_SUCCESS;
    ok.internalErrorCode = 0;
    ok.hHD = hdGetCurrentDevice();
    return ok;
  }
  const HDErrorInfo e = t_errors.back();
  t_errors.pop_back();
  return e;
}

HDstring hdGetErrorString(HDerror errorCode) {
  switch (errorCode) {
    case HD_SUCCESS:
      return "No error";
    case HD_INVALID_ENUM:
      return "Invalid enumerant";
    case HD_INVALID_VALUE:
      return "Invalid value";
    case HD_INVALID_OPERATION:
      return "Invalid operation";
    case HD_BAD_HANDLE:
      return "Invalid device handle";
    case HD_DEVICE_FAULT:
      return "Device fault";
    case HD_DEVICE_ALREADY_INITIATED:
      return "Device already initiated";
    case HD_ILLEGAL_BEGIN:
      return "Illegal begin frame";
    case HD_ILLEGAL_END:
      return "Illegal end frame";
    default:
      return "Unknown error";
  }
}

void hdMakeCurrentDevice(HHD hHD) {
  FakeDevice& d = dev();
  if (!valid_device(d, hHD)) {
    push_error(HD_BAD_HANDLE, hHD);
    return;
  }
  std::lock_guard<std::mutex> lock(d.state_mutex);
  d.current = hHD;
}

HHD hdGetCurrentDevice(void) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  return d.current;
}

void hdDisableDevice(HHD hHD) {
  FakeDevice& d = dev();
  if (!valid_device(d, hHD)) {
    push_error(HD_BAD_HANDLE, hHD);
    return;
  }
  stop_scheduler(d);
  {
    std::lock_guard<std::recursive_mutex> lock(d.tick_mutex);
    d.entries.clear();
  }
  std::lock_guard<std::mutex> lock(d.state_mutex);
  d.initialized = false;
  d.current = HD_INVALID_HANDLE;
  d.in_frame = false;
}

void hdSetSchedulerRate(HDulong nRate) {
  if (nRate < 1 || nRate > 10000) {
    push_error(HD_INVALID_VALUE, hdGetCurrentDevice());
    return;
  }
  dev().rate = nRate;
}

HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback pCallback, void* pUserData, HDushort nPriority) {
  if (pCallback == nullptr) {
    push_error(HD_INVALID_VALUE, hdGetCurrentDevice());
    return 0;
  }
  FakeDevice& d = dev();
  std::lock_guard<std::recursive_mutex> lock(d.tick_mutex);
  const HDSchedulerHandle handle = d.next_handle++;
  d.entries.push_back(Entry{handle, pCallback, pUserData, nPriority});
  std::stable_sort(d.entries.begin(), d.entries.end(),
                   [](const Entry& a, const Entry& b) { return a.priority > b.priority; });
  return handle;
}

void hdStartScheduler(void) {
  FakeDevice& d = dev();
  {
    std::lock_guard<std::mutex> lock(d.state_mutex);
    if (!d.initialized) {
      push_error(HD_INVALID_OPERATION, HD_INVALID_HANDLE);
      return;
    }
  }
  std::lock_guard<std::mutex> lock(d.control_mutex);
  if (d.thread.joinable()) return;  // already running
  d.stop = false;
  d.thread = std::thread([&d] { scheduler_loop(d); });
}

void hdStopScheduler(void) { stop_scheduler(dev()); }

void hdUnschedule(HDSchedulerHandle hHandle) {
  FakeDevice& d = dev();
  std::lock_guard<std::recursive_mutex> lock(d.tick_mutex);  // waits for a running tick
  std::erase_if(d.entries, [&](const Entry& x) { return x.handle == hHandle; });
}

void hdBeginFrame(HHD hHD) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  if (!d.initialized || hHD != kDevice) {
    push_error(HD_BAD_HANDLE, hHD);
    return;
  }
  if (d.in_frame) {
    push_error(HD_ILLEGAL_BEGIN, hHD);
    return;
  }
  const double t = std::chrono::duration<double>(Clock::now() - d.epoch).count();
  script_transform(t, d.frame_transform);
  d.frame_buttons = script_buttons(t);
  d.in_frame = true;
}

void hdEndFrame(HHD hHD) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  if (!d.initialized || hHD != kDevice) {
    push_error(HD_BAD_HANDLE, hHD);
    return;
  }
  if (!d.in_frame) {
    push_error(HD_ILLEGAL_END, hHD);
    return;
  }
  d.in_frame = false;
  ++d.frames_completed;
  if (d.error_after >= 0 && d.frames_completed > d.error_after) push_error(HD_DEVICE_FAULT, hHD, 3);
}

void hdGetDoublev(HDenum pname, HDdouble* params) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  if (pname != HD_CURRENT_TRANSFORM) {
    push_error(HD_INVALID_ENUM, d.current);
  } else if (params == nullptr) {
    push_error(HD_INVALID_VALUE, d.current);
  } else if (!d.in_frame) {
    push_error(HD_INVALID_OPERATION, d.current);
  } else {
    std::memcpy(params, d.frame_transform, sizeof(d.frame_transform));
  }
}

void hdGetIntegerv(HDenum pname, HDint* params) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  if (pname != HD_CURRENT_BUTTONS) {
    push_error(HD_INVALID_ENUM, d.current);
  } else if (params == nullptr) {
    push_error(HD_INVALID_VALUE, d.current);
  } else if (!d.in_frame) {
    push_error(HD_INVALID_OPERATION, d.current);
  } else {
    *params = d.frame_buttons;
  }
}

HDenum hdCheckCalibration(void) {
  FakeDevice& d = dev();
  std::lock_guard<std::mutex> lock(d.state_mutex);
  if (!d.in_frame) push_error(HD_INVALID_OPERATION, d.current);
  return d.calibration;
}

}  // extern "C"
