// SimNode's scenarios (coco/sim_node/sim_node.h): loading a household on a COCO_SIM_SCENARIO
// request, answering re-sent requests, and recording the loaded one so a restart comes back
// to it.
#include <spdlog/spdlog.h>

#include "coco/core/util.h"
#include "coco/sim_node/sim_node.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::sim_node {

void SimNode::EnableScenarios(SimulatorFactory make, std::string state_path) {
  make_ = std::move(make);
  state_path_ = std::move(state_path);
  if (!state_path_.empty()) last_answer_ = ReadScenarioState(state_path_);
  bus_->Subscribe<coco_lcm::sim_scenario_t>(
      transport::kSimScenario, [this](const coco_lcm::sim_scenario_t& m) {
        const transport::SimScenario s =
            transport::DecodeSimScenario(m);  // throws naming the field
        if (s.status != transport::SimScenario::Status::kRequest) return;
        OnScenario(s);
      });
}

bool SimNode::SaveScenario() {
  if (state_path_.empty() || !last_answer_ ||
      last_answer_->status != transport::SimScenario::Status::kLoaded)
    return answer_saved_ = true;
  try {
    WriteScenarioState(state_path_, *last_answer_);
    answer_saved_ = true;
  } catch (const std::exception& e) {
    if (answer_saved_)  // once per scenario, not per re-send
      spdlog::error("scenario {}: loaded but not recorded ({}); not answering until it is",
                    last_answer_->request_id, e.what());
    answer_saved_ = false;
  }
  return answer_saved_;
}

void SimNode::OnScenario(const transport::SimScenario& request) {
  if (last_answer_ && last_answer_->request_id == request.request_id) {  // a re-sent request
    if (!answer_saved_ && !SaveScenario()) return;  // still not durable: no answer yet
    bus_->Publish(transport::kSimScenarioStatus,
                  transport::EncodeSimScenario(*last_answer_, core::NowUtime()));
    return;
  }
  transport::SimScenario answer;
  answer.request_id = request.request_id;
  answer.layout_path = request.layout_path;
  try {
    const core::Household truth = core::LoadLayout(request.layout_path);
    std::unique_ptr<Simulator> next = make_(truth);
    owned_ = std::move(next);  // the old simulator goes only once the new one exists
    sim_ = owned_.get();
    known_ = sim_->KnownLayout();
    ++scenarios_loaded_;
    answer.status = transport::SimScenario::Status::kLoaded;
    answer.layout_name = truth.name;
    spdlog::info("scenario {}: loaded '{}' from {} ({} rooms, {} surfaces, {} objects)",
                 request.request_id, truth.name, request.layout_path, truth.rooms.size(),
                 truth.surfaces.size(), truth.objects.size());
    PublishWorld();
    PublishRobotState();
  } catch (const std::exception& e) {
    answer.status = transport::SimScenario::Status::kFailed;
    answer.reason = e.what();
    spdlog::warn("scenario {}: cannot load {}: {} (household unchanged)", request.request_id,
                 request.layout_path, e.what());
  }
  last_answer_ = answer;
  answer_saved_ = true;
  if (!SaveScenario()) return;  // LOADED only once a restart would come back to it
  bus_->Publish(transport::kSimScenarioStatus,
                transport::EncodeSimScenario(answer, core::NowUtime()));
}

}  // namespace coco::sim_node
