// hrcscan keygen: a new key for the authenticated haptic packet (version 2,
// core/drivers/HAPTIC_PACKET.md): 32 bytes from the OS random source, written
// as one line of 64 hex digits, atomically, with mode 0600. Never replaces an
// existing file unless --force. Give the same file to `haptic.key_file` in the
// deploy YAML and to the sender (hrcscan_touch_bridge --key-file, your script).

#include <iostream>

#include "core/drivers/haptic_key_file.hpp"
#include "experiments/cli/verb.hpp"

namespace hrcscan::cli {

class KeygenVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--out", out_, "the key file to write (mode 0600; one line of 64 hex digits)")->required();
    app.add_flag("--force", force_, "replace an existing file (every sender then needs the new key)");
  }

  int run() override {
    drivers::write_haptic_key_file(out_, drivers::random_haptic_key(), force_);
    std::cerr << "hrcscan keygen: wrote a new haptic key to " << out_
              << " (mode 0600): set haptic.key_file to it and give it to the sender\n";
    return 0;
  }

 private:
  std::string out_;
  bool force_ = false;
};

HRCSCAN_REGISTER_VERB(KeygenVerb, "keygen", "Write a new key for signed haptic packets (HAPTIC_PACKET.md)")

}  // namespace hrcscan::cli
