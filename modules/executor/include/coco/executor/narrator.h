// Narrates an episode for a person: one line per plan, action, outcome, detect result and
// belief update. Pure formatting over core types; the renderer is plugged in by the tool.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "coco/core/belief.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"

namespace coco::executor {

/// One line for an action ("detect apple @ table (kitchen) bel=0.500 cost=2.0"), read from the
/// action table; throws std::invalid_argument for a kind without a row.
std::string DescribeAction(const core::Action& a);

class Narrator {
 public:
  /// Draws the belief of `object` to `png_path` (e.g. with modules/render).
  using RenderFn = std::function<void(const core::Household& known, const core::RobotState& robot,
                                      const core::BeliefState& belief, const std::string& object,
                                      const std::string& png_path)>;

  Narrator(std::string target, std::string artifacts_dir, std::ostream* out);
  void set_renderer(RenderFn fn) { render_ = std::move(fn); }

  void OnWorld(const core::Household& known);
  void OnRobotState(const core::RobotState& s) { robot_ = s; }
  void OnPlan(const core::Plan& plan);
  void OnCommand(int64_t id, const core::Action& a);
  void OnStatus(int64_t id, const core::ActionResult& r);
  void OnObservation(const core::Observation& o);
  void OnBelief(const core::BeliefState& b);
  void OnFinished(const core::EpisodeReport& r);
  /// The household memory (COCO_MEMORY): one line the first time, then nothing until the
  /// episode ends ("memory: 14 objects remembered ...").
  void OnMemory(const core::MemorySummary& m);
  /// "memory: N entries, K objects remembered (mug on table 0.93, ...), move rate X / h".
  static std::string MemoryLine(const core::MemorySummary& m, int n);

  const std::optional<core::Household>& world() const { return world_; }
  /// "table/kitchen 0.61 | coffee_table/living_room 0.20 | ..." (top `n` surfaces).
  static std::string TopOfBelief(const core::Household& h, const core::ObjectBelief& b, int n);
  /// The final summary line.
  static std::string EpisodeLine(const core::EpisodeReport& r);

 private:
  std::string target_;
  std::string artifacts_;
  std::ostream* out_;
  RenderFn render_;
  std::optional<core::Household> world_;
  core::RobotState robot_;
  std::map<int64_t, core::Action> commands_;
  int64_t last_belief_seq_ = -1;
  int step_ = 0;
  int64_t last_plan_ = 0;
  bool memory_told_ = false;
};

}  // namespace coco::executor
