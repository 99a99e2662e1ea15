/* A FAKE of OpenHaptics' HDAPI, for tests only (tests/emulator/fake_openhaptics).
 *
 * It declares, with HDAPI's names and C signatures, exactly the subset that
 * core/drivers/touch_bridge.cpp uses, so that the real bridge compiles and runs
 * against a scripted "device" (fake_hd.cpp) where OpenHaptics is not installed.
 * Written from the documented API contract; no OpenHaptics code. Constant values
 * follow the published ones where the bridge or the test could see them.
 *
 * The scripted device (t = seconds since the script epoch, see below):
 *
 *   HD_CURRENT_TRANSFORM  column-major 4x4, like the real device: m[0..2] is the
 *                         first column of R, m[12..14] the position, in MILLIMETRES:
 *                           p(t) = ( 10 sin(2 pi t),  20,  -30 t ) mm
 *                           R(t) = rotation by angle 0.7 t rad about the unit axis
 *                                  (1, 2, 2) / 3  (R maps stylus into base coordinates)
 *   HD_CURRENT_BUTTONS    HD_DEVICE_BUTTON_1 held while floor(t / 0.1) is odd
 *                         (alternate 100-ms windows), no other button.
 *
 * State is sampled once per frame, at hdBeginFrame; hdGet* of HD_CURRENT_* outside
 * a frame is an HD_INVALID_OPERATION error (stricter than a real device may be).
 * Errors go on a per-thread stack (a callback sees the scheduler thread's errors);
 * hdGetError pops the newest, or returns HD_SUCCESS when the stack is empty.
 * The scheduler is one thread that calls the scheduled callbacks, highest
 * priority first, at the hdSetSchedulerRate rate (default 1000 Hz).
 *
 * Environment, read by hdInitDevice:
 *   HRCSCAN_FAKE_HD_FAIL_INIT=1       hdInitDevice fails: HD_DEVICE_FAULT, HD_INVALID_HANDLE.
 *   HRCSCAN_FAKE_HD_ERROR_AFTER=N     the first N frames are clean; from frame N+1 on,
 *                                     hdEndFrame reports HD_DEVICE_FAULT (an amplifier /
 *                                     stylus fault that persists).
 *   HRCSCAN_FAKE_HD_CALIBRATION=S     hdCheckCalibration's answer: "ok" (default), "update"
 *                                     (HD_CALIBRATION_NEEDS_UPDATE) or "manual"
 *                                     (HD_CALIBRATION_NEEDS_MANUAL_INPUT); it must be called
 *                                     inside a frame (else HD_INVALID_OPERATION).
 *   HRCSCAN_FAKE_HD_EPOCH_NS=T        the script's t = 0 is CLOCK_MONOTONIC (steady_clock)
 *                                     time T ns, so another process can evaluate the
 *                                     script; default: the hdInitDevice call.
 * Device names: HD_DEFAULT_DEVICE, "" and "Default Device" open the fake device;
 * any other name fails with HD_DEVICE_FAULT.
 */
#ifndef HRCSCAN_FAKE_OPENHAPTICS_HD_H
#define HRCSCAN_FAKE_OPENHAPTICS_HD_H

#ifdef __cplusplus
extern "C" {
#endif

typedef unsigned int HHD;
typedef double HDdouble;
typedef int HDint;
typedef unsigned long HDulong;
typedef unsigned short HDushort;
typedef unsigned int HDenum;
typedef unsigned int HDerror;
typedef const char* HDstring;

typedef struct {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
} HDErrorInfo;

#define HD_SUCCESS 0x0000
#define HD_DEVICE_ERROR(x) (((x).errorCode) != HD_SUCCESS)

typedef unsigned int HDCallbackCode;
#define HDCALLBACK
#define HD_CALLBACK_DONE 0
#define HD_CALLBACK_CONTINUE 1
typedef HDCallbackCode(HDCALLBACK* HDSchedulerCallback)(void* pUserData);
typedef unsigned long HDSchedulerHandle;

#define HD_DEFAULT_DEVICE 0
#define HD_CURRENT_BUTTONS 0x2000
#define HD_CURRENT_TRANSFORM 0x2052
#define HD_DEVICE_BUTTON_1 (1 << 0)
#define HD_MAX_SCHEDULER_PRIORITY 0xffff
#define HD_CALIBRATION_OK 0x5000
#define HD_CALIBRATION_NEEDS_UPDATE 0x5001
#define HD_CALIBRATION_NEEDS_MANUAL_INPUT 0x5002

/* Beyond touch_bridge.cpp's subset: what the fake reports, and its test checks. */
#define HD_INVALID_HANDLE 0xFFFFFFFF
#define HD_INVALID_ENUM 0x0100
#define HD_INVALID_VALUE 0x0101
#define HD_INVALID_OPERATION 0x0102
#define HD_BAD_HANDLE 0x0104
#define HD_DEVICE_FAULT 0x0300
#define HD_DEVICE_ALREADY_INITIATED 0x0301
#define HD_ILLEGAL_BEGIN 0x0400
#define HD_ILLEGAL_END 0x0401

HHD hdInitDevice(HDstring pConfigName);
HDErrorInfo hdGetError(void);
HDstring hdGetErrorString(HDerror errorCode);
void hdMakeCurrentDevice(HHD hHD);
HHD hdGetCurrentDevice(void);
void hdDisableDevice(HHD hHD);

void hdSetSchedulerRate(HDulong nRate);
HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback pCallback, void* pUserData, HDushort nPriority);
void hdStartScheduler(void);
void hdStopScheduler(void);
void hdUnschedule(HDSchedulerHandle hHandle);

void hdBeginFrame(HHD hHD);
void hdEndFrame(HHD hHD);
void hdGetDoublev(HDenum pname, HDdouble* params);
void hdGetIntegerv(HDenum pname, HDint* params);
HDenum hdCheckCalibration(void);

#ifdef __cplusplus
}
#endif

#endif /* HRCSCAN_FAKE_OPENHAPTICS_HD_H */
