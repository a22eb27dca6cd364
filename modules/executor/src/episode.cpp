#include "coco/executor/episode.h"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <stdexcept>

namespace coco::executor {

using nlohmann::json;

void ExecutorConfig::Read(core::ConfigReader& r) {
  r.Get("replan_limit", &replan_limit, core::Range::NonNegative());
  r.Get("plan_budget_s", &plan_budget_s, core::Range::Positive());
  r.Get("plan_timeout_s", &plan_timeout_s, core::Range::Positive());
  // Asking again before the planner can answer would drop every answer as stale.
  if (plan_timeout_s <= plan_budget_s) r.Fail("plan_timeout_s", "must exceed plan_budget_s");
  r.Get("plan_resend_s", &plan_resend_s, core::Range::Positive());
  r.Get("action_resend_s", &action_resend_s, core::Range::Positive());
  r.Get("action_timeout_s", &action_timeout_s, core::Range::Positive());
  r.Get("belief_resend_s", &belief_resend_s, core::Range::Positive());
  r.Get("belief_timeout_s", &belief_timeout_s, core::Range::Positive());
  r.Get("no_plan_limit", &no_plan_limit, core::Range::NonNegative());
  r.Get("seed", &seed);
}

const char* Episode::ToString(State s) {
  switch (s) {
    case State::kIdle:
      return "idle";
    case State::kPlanning:
      return "planning";
    case State::kExecuting:
      return "executing";
    case State::kWaitingBelief:
      return "waiting_belief";
    case State::kDone:
      return "done";
  }
  return "unknown";
}

Episode::Episode(const ExecutorConfig& cfg, EpisodePort* port) : cfg_(cfg), port_(port) {
  if (!port_) throw std::invalid_argument("Episode needs an EpisodePort");
}

int Episode::Limit() const {
  return task_.replan_limit > 0 ? task_.replan_limit : cfg_.replan_limit;
}

void Episode::Start(const Task& task, const core::RobotState& robot, int64_t belief_seq,
                    double now_s) {
  if (task.target_object.empty()) throw std::invalid_argument("task has no target_object");
  if (task.goal_surface.empty()) throw std::invalid_argument("task has no goal_surface");
  task_ = task;
  robot_ = robot;
  belief_seq_ = belief_seq;
  report_ = core::EpisodeReport{};
  report_.episode_id = task.episode_id;
  report_.method = task.method;
  report_.target_object = task.target_object;
  report_.goal_surface = task.goal_surface;
  queue_.clear();
  in_flight_id_ = 0;
  RequestPlan(now_s);
}

void Episode::RequestPlan(double now_s) {
  state_ = State::kPlanning;
  core::PlanRequest rq;
  rq.request_id = ++request_id_;
  rq.target_object = task_.target_object;
  rq.goal_surface = task_.goal_surface;
  rq.robot = robot_;
  rq.belief_seq = belief_seq_;
  rq.time_budget_s = cfg_.plan_budget_s;
  rq.seed = cfg_.seed + static_cast<uint64_t>(report_.plans);
  requested_at_s_ = resent_at_s_ = now_s;
  request_ = rq;
  port_->RequestPlan(rq);
}

void Episode::OnPlan(const core::Plan& plan, double now_s) {
  if (paused_ || state_ != State::kPlanning || plan.request_id != request_id_) return;  // stale
  ++report_.plans;
  report_.planning_s += plan.planning_time_s;
  if (plan.status != core::PlanStatus::kSolved) {
    const std::string why =
        std::string("planner: ") + core::ToString(plan.status) + ": " + plan.reason;
    if (cfg_.no_plan_limit > 0 && ++no_plan_streak_ >= cfg_.no_plan_limit) {
      ++report_.replans;
      Finish(false,
             "stuck: no plan " + std::to_string(no_plan_streak_) + " times in a row; last: " + why);
      return;
    }
    Replan(why, now_s);
    return;
  }
  no_plan_streak_ = 0;
  queue_.clear();
  for (const auto& a : plan.actions) {
    queue_.push_back(a);
    if (core::SpecOf(a.kind).Has(core::kFlagObserves)) break;  // up to and including it
  }
  state_ = State::kExecuting;
  SendNext(now_s);
}

void Episode::SendNext(double now_s) {
  if (queue_.empty()) {
    // The plan ran to its end without a detect: its last step achieved the goal.
    Finish(true, "goal reached");
    return;
  }
  in_flight_ = queue_.front();
  queue_.pop_front();
  in_flight_id_ = next_command_id_++;
  sent_at_s_ = now_s;
  running_ = false;
  port_->SendAction(in_flight_id_, in_flight_);
}

void Episode::OnActionStatus(int64_t command_id, const core::ActionResult& result, double now_s) {
  if (paused_ || state_ != State::kExecuting || command_id != in_flight_id_) return;  // stale
  if (result.outcome == core::ActionOutcome::kRunning) {
    running_ = true;  // the robot has it: re-send only every action_timeout_s now
    return;
  }
  report_.execution_s += result.duration_s;
  const core::ActionKind kind = in_flight_.kind;
  if (result.outcome != core::ActionOutcome::kSucceeded) {
    Replan(std::string(core::ToString(kind)) + " " + core::ToString(result.outcome) + ": " +
               result.reason,
           now_s);
    return;
  }
  const core::ActionSpec& spec = core::SpecOf(kind);
  if (spec.Has(core::kFlagMovesBase)) report_.base_distance += core::PathLength(in_flight_.path);
  if (spec.Has(core::kFlagObserves)) {
    core::DetectRecord rec;
    rec.object = in_flight_.object;
    rec.surface = in_flight_.surface;
    rec.room = in_flight_.room;
    rec.belief = in_flight_.belief;  // bel(x_r, x_s) the planner charged DetectCost for
    report_.detects.push_back(rec);
    wait_for_command_ = command_id;
    if (auto it = observed_.find(command_id); it != observed_.end()) FillDetect(it->second);
    wait_since_s_ = resent_at_s_ = now_s;
    state_ = State::kWaitingBelief;
    port_->Report(report_);
    // The belief that folds in this look may have arrived before the status did.
    if (last_belief_command_ >= command_id) OnBelief(belief_seq_, last_belief_command_, now_s);
    return;
  }
  SendNext(now_s);
}

void Episode::OnObservation(const core::Observation& obs) {
  if (obs.command_id == 0) return;
  ObservedClasses seen;
  for (const auto& d : obs.detections) seen.push_back(d.object_class);
  observed_[obs.command_id] = seen;
  while (observed_.size() > 16) observed_.erase(observed_.begin());
  if (!report_.detects.empty() && obs.command_id == wait_for_command_) FillDetect(seen);
}

void Episode::FillDetect(const ObservedClasses& seen) {
  core::DetectRecord& rec = report_.detects.back();
  rec.found = false;
  rec.co_detected.clear();
  for (const auto& c : seen) {
    if (c == task_.target_object) {
      rec.found = true;
    } else {
      rec.co_detected.push_back(c);
    }
  }
}

void Episode::OnBelief(int64_t seq, int64_t last_command_id, double now_s) {
  belief_seq_ = std::max(belief_seq_, seq);
  last_belief_command_ = std::max(last_belief_command_, last_command_id);
  if (paused_ || state_ != State::kWaitingBelief || last_command_id < wait_for_command_) return;
  const bool found = !report_.detects.empty() && report_.detects.back().found;
  port_->Report(report_);
  if (found) {
    RequestPlan(now_s);  // found: plan the fetch; not a failure, so not a replan
  } else {
    Replan("detect of " + task_.target_object + " on " + report_.detects.back().surface +
               ": not found",
           now_s);
  }
}

void Episode::NoteFallback(const std::string& what) {
  for (const auto& f : report_.fallbacks)
    if (f == what) return;
  report_.fallbacks.push_back(what);
}

void Episode::Tick(double now_s) {
  if (paused_) return;  // restored: its timers and robot state are the dead process's
  switch (state_) {
    case State::kPlanning:
      if (now_s - requested_at_s_ > cfg_.plan_timeout_s) {
        spdlog::warn("no plan for request {} after {:.0f} s, asking again", request_id_,
                     cfg_.plan_timeout_s);
        RequestPlan(now_s);
      } else if (now_s - resent_at_s_ > cfg_.plan_resend_s) {
        spdlog::info("no plan for request {} after {:.1f} s: sending it again", request_id_,
                     now_s - requested_at_s_);
        resent_at_s_ = now_s;
        port_->RequestPlan(request_);  // the same request: a lost one, or its lost plan
      }
      break;
    case State::kExecuting: {
      const double period = running_ ? cfg_.action_timeout_s : cfg_.action_resend_s;
      if (now_s - sent_at_s_ > period) {
        spdlog::info("no {} for command {} after {:.1f} s, sending it again",
                     running_ ? "final status" : "status", in_flight_id_, now_s - sent_at_s_);
        sent_at_s_ = now_s;
        port_->SendAction(in_flight_id_, in_flight_);
      }
      break;
    }
    case State::kWaitingBelief:
      if (now_s - wait_since_s_ > cfg_.belief_timeout_s) {
        spdlog::warn("no belief including detect {} after {:.0f} s, replanning on the latest",
                     wait_for_command_, cfg_.belief_timeout_s);
        OnBelief(belief_seq_, wait_for_command_, now_s);
      } else if (now_s - resent_at_s_ > cfg_.belief_resend_s &&
                 in_flight_id_ == wait_for_command_) {
        // A lost observation is never re-published by itself; the robot replays a finished
        // command's look when its id comes again, and the estimator applies each look once.
        spdlog::info("no belief including detect {} after {:.1f} s: sending the detect again",
                     wait_for_command_, now_s - wait_since_s_);
        resent_at_s_ = now_s;
        port_->SendAction(in_flight_id_, in_flight_);
      }
      break;
    default:
      break;
  }
}

void Episode::Replan(const std::string& why, double now_s) {
  ++report_.replans;
  spdlog::info("replan {}: {}", report_.replans, why);
  if (report_.replans > Limit()) {
    Finish(false, "replan limit " + std::to_string(Limit()) + " reached; last: " + why);
    return;
  }
  port_->Report(report_);
  RequestPlan(now_s);
}

void Episode::Finish(bool success, const std::string& reason) {
  state_ = State::kDone;
  report_.finished = true;
  report_.success = success;
  report_.reason = reason;
  port_->Report(report_);
}

namespace {

json ActionToJson(const core::Action& a) {
  json path = json::array();
  for (const auto& p : a.path) path.push_back({p.x, p.y, p.yaw});
  return {{"kind", static_cast<int>(a.kind)},
          {"object", a.object},
          {"surface", a.surface},
          {"room", a.room},
          {"path", path},
          {"head", {a.head_pan, a.head_tilt}},
          {"head_height", a.head_height_m},
          {"target", {a.target.x(), a.target.y(), a.target.z()}},
          {"cost", a.cost},
          {"belief", a.belief},
          {"timeout_s", a.timeout_s}};
}

core::Action ActionFromJson(const json& j) {
  core::Action a;
  const core::ActionSpec* spec = core::FindActionByWire(j.at("kind").get<int>());
  if (!spec)
    throw std::invalid_argument("action kind " + std::to_string(j.at("kind").get<int>()) +
                                " is not in the action table (coco/core/actions.h)");
  a.kind = spec->kind;
  a.object = j.at("object");
  a.surface = j.at("surface");
  a.room = j.at("room");
  for (const auto& p : j.at("path"))
    a.path.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  a.head_pan = j.at("head")[0];
  a.head_tilt = j.at("head")[1];
  a.head_height_m = j.value("head_height", 0.0);  // absent in snapshots before the lift
  a.target = Eigen::Vector3d(j.at("target")[0].get<double>(), j.at("target")[1].get<double>(),
                             j.at("target")[2].get<double>());
  a.cost = j.at("cost");
  a.belief = j.value("belief", 0.0);  // absent in snapshots before the detect belief field
  a.timeout_s = j.at("timeout_s");
  return a;
}

}  // namespace

std::string Episode::Snapshot() const {
  json detects = json::array();
  for (const auto& d : report_.detects) {
    detects.push_back({{"object", d.object},
                       {"surface", d.surface},
                       {"room", d.room},
                       {"found", d.found},
                       {"belief", d.belief},
                       {"co", d.co_detected}});
  }
  json queue = json::array();
  for (const auto& a : queue_) queue.push_back(ActionToJson(a));
  json j = {
      {"version", 1},
      {"task",
       {{"episode_id", task_.episode_id},
        {"target", task_.target_object},
        {"goal", task_.goal_surface},
        {"method", task_.method},
        {"replan_limit", task_.replan_limit}}},
      {"state", static_cast<int>(state_)},
      {"report",
       {{"replans", report_.replans},
        {"plans", report_.plans},
        {"planning_s", report_.planning_s},
        {"execution_s", report_.execution_s},
        {"base_distance", report_.base_distance},
        {"detects", detects},
        {"fallbacks", report_.fallbacks},
        {"finished", report_.finished},
        {"success", report_.success},
        {"reason", report_.reason}}},
      {"in_flight", ActionToJson(in_flight_)},
      {"in_flight_id", in_flight_id_},
      {"queue", queue},
      {"request_id", request_id_},
      {"belief_seq", belief_seq_},
      {"wait_for_command", wait_for_command_},
      {"last_belief_command", last_belief_command_},
      {"next_command_id", next_command_id_},
      {"no_plan_streak", no_plan_streak_},
  };
  return j.dump();
}

void Episode::Restore(const std::string& snapshot) {
  const json j = json::parse(snapshot);  // throws json::exception with position
  if (j.at("version").get<int>() != 1) throw std::runtime_error("unknown episode snapshot version");
  const json& t = j.at("task");
  task_.episode_id = t.at("episode_id");
  task_.target_object = t.at("target");
  task_.goal_surface = t.at("goal");
  task_.method = t.at("method");
  task_.replan_limit = t.at("replan_limit");
  state_ = static_cast<State>(j.at("state").get<int>());
  const json& r = j.at("report");
  report_ = core::EpisodeReport{};
  report_.episode_id = task_.episode_id;
  report_.method = task_.method;
  report_.target_object = task_.target_object;
  report_.goal_surface = task_.goal_surface;
  report_.replans = r.at("replans");
  report_.plans = r.at("plans");
  report_.planning_s = r.at("planning_s");
  report_.execution_s = r.at("execution_s");
  report_.base_distance = r.at("base_distance");
  for (const auto& d : r.at("detects")) {
    core::DetectRecord rec;
    rec.object = d.at("object");
    rec.surface = d.at("surface");
    rec.room = d.at("room");
    rec.found = d.at("found");
    rec.belief = d.at("belief");
    rec.co_detected = d.at("co").get<std::vector<std::string>>();
    report_.detects.push_back(rec);
  }
  report_.fallbacks = r.at("fallbacks").get<std::vector<std::string>>();
  report_.finished = r.at("finished");
  report_.success = r.at("success");
  report_.reason = r.at("reason");
  in_flight_ = ActionFromJson(j.at("in_flight"));
  in_flight_id_ = j.at("in_flight_id");
  queue_.clear();
  for (const auto& a : j.at("queue")) queue_.push_back(ActionFromJson(a));
  request_id_ = j.at("request_id");
  belief_seq_ = j.at("belief_seq");
  wait_for_command_ = j.at("wait_for_command");
  last_belief_command_ = j.at("last_belief_command");
  next_command_id_ = j.at("next_command_id");
  no_plan_streak_ = j.value("no_plan_streak", 0);  // absent in snapshots before it existed
  paused_ = state_ != State::kDone && state_ != State::kIdle;
}

void Episode::Resume(const core::RobotState& robot, int64_t belief_seq, double now_s) {
  robot_ = robot;
  belief_seq_ = std::max(belief_seq_, belief_seq);
  paused_ = false;
  switch (state_) {
    case State::kExecuting:
      // The robot answers a repeated command id with its recorded status (idempotent).
      sent_at_s_ = now_s;
      running_ = false;
      port_->SendAction(in_flight_id_, in_flight_);
      break;
    case State::kWaitingBelief:
      wait_since_s_ = resent_at_s_ = now_s;
      // The belief that folds in the look may have come while we were paused.
      if (last_belief_command_ >= wait_for_command_)
        OnBelief(belief_seq_, last_belief_command_, now_s);
      break;
    case State::kPlanning:
      RequestPlan(now_s);
      break;
    default:
      break;
  }
}

}  // namespace coco::executor
