// The executor tests' EpisodePort: records every plan request, action and report.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "coco/executor/episode.h"

namespace coco::executor::test {

struct RecordingPort : EpisodePort {
  std::vector<core::PlanRequest> requests;
  std::vector<std::pair<int64_t, core::Action>> actions;
  std::vector<core::EpisodeReport> reports;
  void RequestPlan(const core::PlanRequest& r) override { requests.push_back(r); }
  void SendAction(int64_t id, const core::Action& a) override { actions.push_back({id, a}); }
  void Report(const core::EpisodeReport& r) override { reports.push_back(r); }
};

}  // namespace coco::executor::test
