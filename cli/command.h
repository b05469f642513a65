// Subcommand registry of the `boneless` executable. Each cli/cmd_<name>.cpp registers one
// subcommand with a static Registration; main() builds the CLI11 app from the registry.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace boneless::cli {

struct Command {
  std::string name;
  std::string summary;
  // Adds options to `sub` and returns the function that runs the command (exit code).
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

std::vector<Command>& registry();

struct Registration {
  explicit Registration(Command c) { registry().push_back(std::move(c)); }
};

// Exit codes shared by every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // the job failed (internal error, solver gave up...)
constexpr int kExitBadInput = 2; // boneless::InputError: a bad file or argument

}  // namespace boneless::cli
