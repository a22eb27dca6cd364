// The scenario state file of coco_sim (SimNode::EnableScenarios): which household a
// restarted simulator of the same launch comes back in. JSON, written atomically.
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <cstdlib>

#include "coco/core/util.h"
#include "coco/sim_node/sim_node.h"

namespace coco::sim_node {

std::optional<transport::SimScenario> SimNode::ReadScenarioState(const std::string& state_path) {
  std::string text;
  if (state_path.empty() || !core::ReadFile(state_path, &text)) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    // Only a restart within the same launch (coco-launch sets COCO_LAUNCH_ID): a new run
    // starts in its --layout, not in the household a previous run ended in.
    const char* launch = std::getenv("COCO_LAUNCH_ID");
    if (launch && j.value("launch_id", std::string()) != launch) return std::nullopt;
    transport::SimScenario s;
    s.request_id = j.at("request_id").get<int64_t>();
    s.layout_path = j.at("layout_path").get<std::string>();
    s.layout_name = j.at("layout_name").get<std::string>();
    s.status = transport::SimScenario::Status::kLoaded;
    return s;
  } catch (const std::exception& e) {
    spdlog::warn("{}: unreadable scenario state ({}); starting from --layout", state_path,
                 e.what());
    return std::nullopt;
  }
}

void SimNode::WriteScenarioState(const std::string& state_path,
                                 const transport::SimScenario& loaded) {
  const char* launch = std::getenv("COCO_LAUNCH_ID");
  const nlohmann::json j = {{"request_id", loaded.request_id},
                            {"layout_path", loaded.layout_path},
                            {"layout_name", loaded.layout_name},
                            {"launch_id", launch ? launch : ""}};
  core::WriteFileAtomic(state_path, j.dump() + "\n");
}

}  // namespace coco::sim_node
