// The `boneless` executable: one subcommand per cli/cmd_<name>.cpp (see command.h).
#include <algorithm>
#include <cstdio>
#include <exception>

#include "cli/command.h"
#include "core/error.h"

namespace boneless::cli {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace boneless::cli

int main(int argc, char** argv) {
  using namespace boneless::cli;
  CLI::App app{"boneless: skeleton-free mocap animation of scanned characters"};
  app.require_subcommand(1);
  auto& commands = registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  std::function<int()> run;
  for (Command& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    auto fn = c.setup(*sub);
    sub->callback([&run, fn] { run = fn; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    return run ? run() : kExitOk;
  } catch (const boneless::InputError& e) {
    std::fprintf(stderr, "boneless: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "boneless: error: %s\n", e.what());
    return kExitFailure;
  }
}
