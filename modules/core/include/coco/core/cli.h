// Command-line conventions of every coco tool and node (docs/tools.md):
//
//   exit 0  done
//   exit 1  the work failed (a file could not be read or written, a run or a server failed)
//   exit 2  bad usage (unknown flag, a value out of range, a required input missing)
//
// `--version` prints the git description of the build; `--help` ends with the exit codes.
// Usage errors are one line on stderr, "tool: --jobs must be >= 1".
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <string>
#include <vector>

namespace coco::core {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitUsage = 2;

/// `git describe --always --dirty --tags` of the source tree when this binary was built.
const char* VersionString();

/// Adds --version and the exit codes (the help footer) to `app`, then parses. Returns -1 to
/// go on, or the code main should return: 0 after --help / --version, kExitUsage after a
/// usage error (printed as one line naming the tool).
int ParseCli(CLI::App& app, int argc, char** argv);

/// Validators for numbers: value >= min ("must be >= min"), value > min ("must be > min");
/// CLI11 names the option ("--jobs: must be >= 1, got 0").
CLI::Validator AtLeast(double min);
CLI::Validator Above(double min);

/// The stacked config files of a tool: `--config A --config B` (B overrides A key by key;
/// given, they replace the default config/coco.yaml, whose values are the structs' defaults,
/// so `--config robot.yaml` alone is config/coco.yaml with the robot's changes) and
/// `--print-config` (print every merged value with the file that set it, then exit 0).
struct ConfigOptions {
  std::vector<std::string> files = {"config/coco.yaml"};
  bool print = false;
};
void AddConfigOptions(CLI::App& app, ConfigOptions* options);
/// With --print-config (which records every config read from then on: ConfigRecord), prints
/// what the binary read, each value with the file:line that set it or "default", on stdout and
/// returns true (main returns 0). Call it after the binary has loaded its config.
bool PrintConfigIfAsked(const ConfigOptions& options);

/// The exit code for an exception caught at the top of main: std::invalid_argument (the
/// user's input: flags, a missing required file) is kExitUsage, anything else kExitFailed.
int ExitCodeFor(const std::exception& e);

}  // namespace coco::core

/// In main, instead of CLI11_PARSE: returns from main on --help, --version or a usage error.
#define COCO_CLI_PARSE(app, argc, argv)                                                    \
  do {                                                                                     \
    if (const int coco_cli_rc = ::coco::core::ParseCli(app, argc, argv); coco_cli_rc >= 0) \
      return coco_cli_rc;                                                                  \
  } while (false)
