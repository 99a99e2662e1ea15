#pragma once
// One `hrcscan <verb>`: each verb lives in its own file in experiments/cli/ and
// registers itself at start-up, so adding a verb touches no other file.
//
//   class ReplayVerb final : public Verb {
//     void setup(CLI::App& app) override { app.add_option("--input", input_)->required(); }
//     int run() override { ...; return 0; }
//   };
//   HRCSCAN_REGISTER_VERB(ReplayVerb, "replay", "Feed a tick log through the controller")
//
// Use the macro in the namespace of the verb class (e.g. inside namespace hrcscan::cli).
//
// run() may throw hrcscan::InputError (bad file or value: one line on stderr,
// exit 2) or any std::exception (exit 1). Exit 2 is bad usage or input.

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hrcscan::cli {

class Verb {
 public:
  virtual ~Verb() = default;
  virtual void setup(CLI::App& app) = 0;
  virtual int run() = 0;
};

struct VerbEntry {
  std::string name;
  std::string help;
  std::function<std::unique_ptr<Verb>()> make;
};

std::vector<VerbEntry>& verb_registry();

inline bool register_verb(VerbEntry entry) {
  verb_registry().push_back(std::move(entry));
  return true;
}

}  // namespace hrcscan::cli

#define HRCSCAN_REGISTER_VERB(Type, name, help)                                                                      \
  namespace {                                                                                                        \
  [[maybe_unused]] const bool registered_##Type =                                                                    \
      ::hrcscan::cli::register_verb({name, help, [] { return std::unique_ptr<::hrcscan::cli::Verb>(new Type()); }}); \
  }
