// The LCM side of coco_estimator: feeds estimator::Session from COCO_WORLD, COCO_TASK,
// COCO_OBSERVATION, COCO_LLM_REPLY, the executor's commands and the robot's action statuses
// (a successful place tells the household memory where the robot put the object) and
// COCO_MEMORY_CMD (forget); publishes COCO_LLM_REQUEST (re-asked until answered), COCO_BELIEF
// (after every change and periodically) and COCO_MEMORY (the household memory's summary).
// After every change the snapshot (belief and memory) is written; a belief or memory goes out
// only once it is in the snapshot (while it cannot be written, e.g. a full disk, the last saved
// belief is re-published, the heartbeat says "degraded" and why, and the write is retried).
// Kept out of coco_estimator because it links LCM (via coco_transport).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "coco/estimator/session.h"
#include "coco/transport/bus.h"
#include "coco_lcm/belief_t.hpp"

namespace coco::estimator {

class EstimatorServer {
 public:
  /// Subscribes and adds its timers to `loop`; `heartbeat` gets the session's state.
  EstimatorServer(Session* session, const EstimatorConfig& cfg, std::string snapshot_path,
                  transport::Bus* bus, transport::Loop* loop, transport::Heartbeat* heartbeat);

  /// The memory summary as COCO_MEMORY carries it (empty layout if there is no memory).
  core::MemorySummary MemorySummary() const;
  /// Every node_publish_period_s (a loop timer): retries a snapshot that could not be
  /// written, then re-publishes the last saved belief.
  void Periodic();
  /// The last change is in the snapshot (false while it cannot be written: a full disk).
  bool durable() const { return durable_; }

 private:
  void After();
  void PublishBelief();
  /// (household, episode) of the session's belief now.
  std::pair<std::string, std::string> Key() const;
  void PublishMemory();
  void SendPending();

  Session* session_;
  EstimatorConfig cfg_;
  std::string snapshot_path_;
  transport::Bus* bus_;
  transport::Heartbeat* heartbeat_;
  std::map<int64_t, core::Action> places_;  ///< place commands sent, by id (their status tells)
  double last_time_s_ = 0.0;  ///< the robot's clock: newest observation or status time [s]
  std::pair<size_t, double> published_memory_{0, -1.0};  ///< (entries, newest time) sent last
  std::pair<std::string, int64_t> logged_{"", -1};  ///< (episode, seq) of the last belief logged
  std::optional<coco_lcm::belief_t> saved_belief_;  ///< the last belief that is in the snapshot
  std::pair<std::string, std::string> saved_key_;   ///< its (household, episode)
  bool durable_ = true;
  double unsaved_since_s_ = 0.0;  ///< monotonic [s]: the first failed snapshot write
  std::string unsaved_reason_;
};

}  // namespace coco::estimator
