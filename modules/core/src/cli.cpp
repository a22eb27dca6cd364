#include "coco/core/cli.h"

#include "coco/core/config.h"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "coco/core/version_string.h"  // generated: cmake/WriteVersion.cmake

namespace coco::core {

const char* VersionString() { return COCO_VERSION_STRING; }

int ParseCli(CLI::App& app, int argc, char** argv) {
  std::string tool = argc > 0 ? argv[0] : "coco";
  if (const size_t slash = tool.rfind('/'); slash != std::string::npos)
    tool = tool.substr(slash + 1);
  app.name(tool);
  app.set_version_flag("--version", tool + " " + VersionString(),
                       "print the build's git description and exit");
  app.footer(
      "Exit codes: 0 done; 1 the work failed (a file, a run or a server); 2 bad usage "
      "(unknown flag, value out of range, required input missing).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << tool << ": " << e.what() << " (--help lists the options)\n";
    return kExitUsage;
  }
  return -1;
}

namespace {
CLI::Validator Bound(double min, bool strict) {
  std::ostringstream d;
  d << (strict ? "> " : ">= ") << min;
  const std::string rule = d.str();
  return CLI::Validator(
      [min, strict, rule](std::string& s) -> std::string {
        double v = 0;
        std::istringstream in(s);
        if (!(in >> v) || !in.eof()) return "expected a number, got '" + s + "'";
        if (strict ? !(v > min) : !(v >= min)) return "must be " + rule + ", got " + s;
        return "";
      },
      rule);
}
}  // namespace

CLI::Validator AtLeast(double min) { return Bound(min, false); }
CLI::Validator Above(double min) { return Bound(min, true); }

void AddConfigOptions(CLI::App& app, ConfigOptions* o) {
  app.add_option("--config", o->files,
                 "config file (YAML); repeat to stack overlays, later files override earlier "
                 "ones key by key (default config/coco.yaml)")
      ->check(CLI::ExistingFile);
  app.add_flag_callback(
      "--print-config",
      [o] {
        o->print = true;
        RecordConfigReads(std::make_shared<ConfigRecord>());  // before the binary reads it
      },
      "print the config this binary uses, each value with the file:line that set it (or "
      "'default'), and exit");
}

bool PrintConfigIfAsked(const ConfigOptions& o) {
  if (!o.print) return false;
  const auto record = RecordedConfigReads();
  if (record && !record->entries.empty()) {
    std::cout << record->Listing();
  } else {  // the binary read nothing yet: the files as merged
    std::cout << ConfigListing(ConfigReader::FromFiles(o.files));
  }
  return true;
}

int ExitCodeFor(const std::exception& e) {
  return dynamic_cast<const std::invalid_argument*>(&e) ? kExitUsage : kExitFailed;
}

}  // namespace coco::core
