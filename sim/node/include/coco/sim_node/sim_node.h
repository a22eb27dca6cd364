// The message side of coco_sim (kept out of coco_simulator, which links no LCM): executes
// COCO_ACTION_CMD through the shared transport::ActionServer (ids, replay, statuses) with the
// Simulator as its synchronous backend, and publishes COCO_ROBOT_STATE / COCO_WORLD. Separate
// from the node's main() so it is tested over memq://.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "coco/core/camera.h"
#include "coco/simulator/simulator.h"
#include "coco/transport/action_server.h"
#include "coco/transport/bus.h"
#include "coco/transport/codec.h"

namespace coco::sim_node {

using sim::Simulator;

class SimNode : public transport::ActionBackend {
 public:
  /// Subscribes to COCO_ACTION_CMD on `bus`. `sim` and `bus` must outlive this. A command:
  /// RUNNING (new ids only), the observation (detect), the robot state, the final status;
  /// a repeated id is answered with the stored result (transport::ActionServer).
  SimNode(Simulator* sim, transport::Bus* bus, core::CameraConfig camera);

  /// The known layout (never the objects), for late joiners.
  void PublishWorld();
  void PublishRobotState() override;

  /// Builds a simulator for a household's ground truth (the node's config and seed).
  using SimulatorFactory = std::function<std::unique_ptr<Simulator>(const core::Household&)>;
  /// Simulation control: subscribes COCO_SIM_SCENARIO. A request loads the layout file it
  /// names, replaces the simulator (robot at the layout's start; the next command ids are
  /// new to it), publishes COCO_WORLD and COCO_ROBOT_STATE of the new household, then the
  /// answer on COCO_SIM_SCENARIO_STATUS (LOADED, or FAILED with the reason and the old
  /// household kept). A repeated request id is answered again without reloading.
  /// With `state_path` the loaded scenario is recorded there (JSON, written atomically) before
  /// LOADED is answered, so a restarted coco_sim comes back in the same household
  /// (ReadScenarioState); if it cannot be written (a full disk) the answer waits: the
  /// re-sent request retries the write.
  void EnableScenarios(SimulatorFactory make, std::string state_path = "");
  /// The scenario recorded in `state_path` by a previous run of this launch (nullopt if
  /// none, unreadable (logged naming the file), or recorded under another $COCO_LAUNCH_ID,
  /// i.e. by an earlier coco-launch). EnableScenarios with the same path answers its request
  /// id again without reloading.
  static std::optional<transport::SimScenario> ReadScenarioState(const std::string& state_path);
  /// Records `loaded` in `state_path` for ReadScenarioState (with $COCO_LAUNCH_ID); throws
  /// what core::WriteFileAtomic throws (a full disk).
  static void WriteScenarioState(const std::string& state_path,
                                 const transport::SimScenario& loaded);
  /// Households loaded through COCO_SIM_SCENARIO since start.
  int64_t scenarios_loaded() const { return scenarios_loaded_; }

  int64_t commands_handled() const { return server_.handled(); }
  /// Wall seconds per simulated second before publishing a result (SimConfig::realtime_factor).
  void set_realtime_factor(double f) { realtime_factor_ = f; }

 private:
  std::optional<transport::ActionDone> Run(int64_t id, const core::Action& action) override;

  void OnScenario(const transport::SimScenario& request);
  /// Writes last_answer_ to state_path_; false (logged) if it cannot.
  bool SaveScenario();

  Simulator* sim_;
  std::unique_ptr<Simulator> owned_;  // the simulator of the last loaded scenario
  SimulatorFactory make_;
  std::optional<transport::SimScenario> last_answer_;
  std::string state_path_;
  bool answer_saved_ = true;  ///< last_answer_ is in state_path_ (or there is none)
  int64_t scenarios_loaded_ = 0;
  transport::Bus* bus_;
  core::Household known_;
  double realtime_factor_ = 0.0;
  transport::ActionServer server_;
};

}  // namespace coco::sim_node
