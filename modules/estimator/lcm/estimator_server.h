// The LCM side of coco_estimator: feeds estimator::Session from COCO_WORLD, COCO_TASK,
// COCO_OBSERVATION, COCO_LLM_REPLY, the executor's commands and the robot's action statuses
// (a successful place tells the household memory where the robot put the object) and
// COCO_MEMORY_CMD (forget); publishes COCO_LLM_REQUEST (re-asked until answered), COCO_BELIEF
// (after every change and periodically) and COCO_MEMORY (the household memory's summary).
// After every change the snapshot (belief and memory) is written. Kept out of coco_estimator
// because it links LCM (via coco_transport).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "coco/estimator/session.h"
#include "coco/transport/bus.h"

namespace coco::estimator {

class EstimatorServer {
 public:
  /// Subscribes and adds its timers to `loop`; `heartbeat` gets the session's state.
  EstimatorServer(Session* session, const EstimatorConfig& cfg, std::string snapshot_path,
                  transport::Bus* bus, transport::Loop* loop, transport::Heartbeat* heartbeat);

  /// The memory summary as COCO_MEMORY carries it (empty layout if there is no memory).
  core::MemorySummary MemorySummary() const;

 private:
  void After();
  void PublishBelief();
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
};

}  // namespace coco::estimator
