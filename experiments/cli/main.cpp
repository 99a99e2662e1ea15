// hrcscan: the command-line front end. Each verb is a file in this folder.

#include <algorithm>
#include <exception>
#include <iostream>

#include "core/io/errors.hpp"
#include "experiments/cli/verb.hpp"

namespace hrcscan::cli {
std::vector<VerbEntry>& verb_registry() {
  static std::vector<VerbEntry> registry;
  return registry;
}
}  // namespace hrcscan::cli

int main(int argc, char** argv) {
  using namespace hrcscan::cli;
  CLI::App app{"hrcscan — human-robot collaborative scanning of uncertain surfaces (Zhao et al. 2023)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hrcscan 0.1.0");
  auto& registry = verb_registry();
  std::sort(registry.begin(), registry.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::vector<std::unique_ptr<Verb>> verbs;
  std::vector<CLI::App*> subs;
  for (const auto& entry : registry) {
    verbs.push_back(entry.make());
    subs.push_back(app.add_subcommand(entry.name, entry.help));
    verbs.back()->setup(*subs.back());
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  for (std::size_t i = 0; i < subs.size(); ++i) {
    if (!subs[i]->parsed()) continue;
    try {
      return verbs[i]->run();
    } catch (const std::exception& e) {  // the error family and its exit codes: core/io/errors.hpp
      std::cerr << "hrcscan " << registry[i].name << ": " << (hrcscan::is_named_error(e) ? "" : "error: ") << e.what()
                << "\n";
      return hrcscan::exit_code(e);
    }
  }
  return 2;
}
