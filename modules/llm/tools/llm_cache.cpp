// coco_llm_cache: export / import / inspect the gateway's SQLite response cache.
//
//   coco_llm_cache --config config/coco.yaml export cache.jsonl
//   coco_llm_cache --config config/coco.yaml import cache.jsonl
//   coco_llm_cache --config config/coco.yaml size
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"

#include <iostream>

#include "coco/llm/cache.h"
#include "coco/llm/config.h"

int main(int argc, char** argv) {
  CLI::App app{"Export, import or count the LLM response cache"};
  std::string db, command, file;
  coco::core::ConfigOptions copts;  // llm.cache_path
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--db", db, "cache file (overrides llm.cache_path)");
  app.add_option("command", command, "export | import | size")
      ->required()
      ->check(CLI::IsMember({"export", "import", "size"}));
  app.add_option("file", file, "JSON-lines file for export/import");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    if (db.empty() || copts.print) db = coco::llm::LoadLlmConfig(copts.files).cache_path;
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (db.empty()) throw std::runtime_error("llm.cache_path is empty in the config and no --db");
    if (command != "size" && file.empty())
      throw std::runtime_error(command + " needs a file argument");
    coco::llm::ResponseCache cache(db);
    if (command == "export")
      std::cout << "exported " << cache.Export(file) << " entries to " << file << "\n";
    if (command == "import")
      std::cout << "imported " << cache.Import(file) << " entries from " << file << "\n";
    if (command == "size") std::cout << cache.Size() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_llm_cache: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
