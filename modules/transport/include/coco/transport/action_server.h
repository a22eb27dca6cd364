// The robot side of the action protocol, shared by coco_sim and coco_ros1_bridge: takes
// COCO_ACTION_CMD, answers on COCO_ACTION_STATUS, and leaves the acting to a backend (the
// simulator, or the HSR through ROS).
//
// Per command id, what the executor sees on the bus:
//   id <= 0                  REJECTED "command_id must be > 0, got N" (not remembered)
//   a finished id            its stored observation (detect), the robot state, its stored
//                            status: no RUNNING, nothing acts again (the executor resends
//                            after a restart)
//   the running id           nothing (a duplicate delivery)
//   a new id                 the running command (if any) is preempted first; then either
//                            REJECTED by ActionBackend::Accept (no RUNNING, not remembered:
//                            a resend is considered again), or RUNNING, and when it ends the
//                            observation (detect), the robot state, the final status
// The robot state goes before the final status because the executor plans from the state it
// holds when the status arrives (e.g. held_object after a pick).
//
// A message that does not decode, or whose fields are invalid (transport::DecodeAction), is
// logged by the Bus with the channel and the field and counted; the process keeps running.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "coco/core/camera.h"
#include "coco/core/robot.h"
#include "coco/transport/bus.h"
#include "coco_lcm/action_command_t.hpp"

namespace coco::transport {

/// How a command ended: its result and, for a detect, what it saw.
struct ActionDone {
  core::ActionResult result;
  std::optional<core::Observation> observation;
};

/// What acts on the commands. Everything is called on the loop thread.
class ActionBackend {
 public:
  virtual ~ActionBackend() = default;
  /// A new command (id > 0, not finished before, nothing running). "" if it can run, else
  /// why not (REJECTED without RUNNING). A backend may set the command up here.
  virtual std::string Accept(int64_t id, const core::Action& action) { return ""; }
  /// Runs the accepted command; its RUNNING has been published. A synchronous backend returns
  /// the result; an asynchronous one returns nullopt and calls ActionServer::Finish(id, ...)
  /// when the command is over.
  virtual std::optional<ActionDone> Run(int64_t id, const core::Action& action) = 0;
  /// Stops the running command `id` (a new command has arrived) and calls
  /// ActionServer::Finish(id, ...) before returning, PREEMPTED with `reason`. Only an
  /// asynchronous backend has a running command; the default throws std::logic_error.
  virtual void Preempt(int64_t id, const std::string& reason);
  /// Publishes the robot state now (before every final status, replays too).
  virtual void PublishRobotState() = 0;
};

class ActionServer {
 public:
  /// Finished commands remembered for replay: the most recent kMaxDone (an episode sends tens).
  static constexpr size_t kMaxDone = 1000;

  /// Subscribes to COCO_ACTION_CMD on `bus`. `camera` goes into every observation message.
  /// `bus` and `backend` must outlive this.
  ActionServer(Bus* bus, ActionBackend* backend, core::CameraConfig camera);
  ActionServer(const ActionServer&) = delete;
  ActionServer& operator=(const ActionServer&) = delete;

  /// The end of the running command `id` (asynchronous backends): publishes the observation
  /// (if any; its command_id is set to `id`), the robot state and the final status, and
  /// remembers them. Throws std::logic_error if `id` is not the running command.
  void Finish(int64_t id, ActionDone done);

  /// The running command's id, if one is running.
  std::optional<int64_t> running() const;
  /// Commands answered from start to end: executed or replayed (not id <= 0, not refused).
  int64_t handled() const { return handled_; }

 private:
  struct Running {
    int64_t id;
    core::ActionKind kind;
  };
  struct Stored {
    core::ActionKind kind;
    ActionDone done;
  };

  void OnCommand(const coco_lcm::action_command_t& msg);
  void Replay(int64_t id, const Stored& s);
  /// Publishes one status; logs the final ones.
  void PublishStatus(int64_t id, core::ActionKind kind, const core::ActionResult& r);
  void Remember(int64_t id, core::ActionKind kind, ActionDone done);

  Bus* bus_;
  ActionBackend* backend_;
  core::CameraConfig camera_;
  std::optional<Running> running_;
  std::map<int64_t, Stored> done_;
  std::deque<int64_t> done_order_;  ///< oldest first, for the bound
  int64_t handled_ = 0;
};

}  // namespace coco::transport
