#pragma once
// The error family: every exception hrcscan throws on purpose, what it means, and the exit
// code `hrcscan` gives it (exit_code() below; experiments/cli/main.cpp prints what() as one
// line, "hrcscan <verb>: ...", and exits with it).
//
//   InputError            (core/io/input_error.hpp) bad input: a YAML, CSV, URDF, key file or
//                         command-line value, named with its file, line or key and what was
//                         expected. Exit 2.
//     ObservabilityError  (identification/observability.hpp) samples that cannot determine a
//                         parameter: an InputError. Exit 2.
//   deploy::RealtimeError the OS refuses what --realtime asks (SCHED_FIFO, mlockall, the CPU),
//                         before any device is touched: the set-up is the input. Exit 2.
//   drivers::DriverError  a device at set-up (connect, handshake, the start-up sequence), named:
//                         the hardware or its link. Exit 1.
//   anything else         a failure of the environment (a full disk) or a bug. Exit 1, "error: ".
//
// Inside the control loop nothing throws: a driver returns false, the safety layer stops and
// the verb exits 1 naming the reason. Exit 0: done, or interrupted and stopped safely.

#include <exception>
#include <stdexcept>

#include "core/io/input_error.hpp"

namespace hrcscan {

namespace drivers {
/// A failure while setting up a device (connect, start-up handshake). Not
/// thrown inside the control loop: there the drivers return false.
class DriverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace drivers

namespace deploy {
/// The OS refused a real-time request of deploy.yaml's `realtime:` (core/deploy/realtime_setup.hpp).
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace deploy

/// The exit code of a verb that ended with `e` (see the table above).
inline int exit_code(const std::exception& e) noexcept {
  if (dynamic_cast<const InputError*>(&e) != nullptr) return 2;
  if (dynamic_cast<const deploy::RealtimeError*>(&e) != nullptr) return 2;
  return 1;
}

/// Whether `e` is one of the family's named errors (printed as is) rather than an unexpected
/// one (printed after "error: ").
inline bool is_named_error(const std::exception& e) noexcept {
  return dynamic_cast<const InputError*>(&e) != nullptr || dynamic_cast<const deploy::RealtimeError*>(&e) != nullptr ||
         dynamic_cast<const drivers::DriverError*>(&e) != nullptr;
}

}  // namespace hrcscan
