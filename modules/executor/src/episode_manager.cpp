#include "coco/executor/episode_manager.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "coco/core/util.h"

namespace coco::executor {

void EpisodeManager::HoldingPort::RequestPlan(const core::PlanRequest& r) {
  if (holding)
    held_.erase(
        std::remove_if(held_.begin(), held_.end(), [](const Out& o) { return o.kind == 0; }),
        held_.end());
  Out o;
  o.kind = 0;
  o.request = r;
  held_.push_back(o);
}

void EpisodeManager::HoldingPort::SendAction(int64_t id, const core::Action& a) {
  if (holding)
    for (const auto& o : held_)
      if (o.kind == 1 && o.id == id) return;
  Out o;
  o.kind = 1;
  o.id = id;
  o.action = a;
  held_.push_back(o);
}

void EpisodeManager::HoldingPort::Report(const core::EpisodeReport& r) {
  if (holding)
    held_.erase(
        std::remove_if(held_.begin(), held_.end(), [](const Out& o) { return o.kind == 2; }),
        held_.end());
  Out o;
  o.kind = 2;
  o.report = r;
  held_.push_back(o);
}

void EpisodeManager::HoldingPort::Flush() {
  std::vector<Out> out;
  out.swap(held_);
  holding = false;
  for (const auto& o : out) {
    if (o.kind == 0) out_->RequestPlan(o.request);
    if (o.kind == 1) out_->SendAction(o.id, o.action);
    if (o.kind == 2) out_->Report(o.report);
  }
}

EpisodeManager::EpisodeManager(const ExecutorConfig& cfg, EpisodePort* port, std::string state_path)
    : cfg_(cfg), hold_(port), state_path_(std::move(state_path)) {
  const std::filesystem::path p(state_path_);
  if (!state_path_.empty() && p.has_parent_path())
    std::filesystem::create_directories(p.parent_path());
  Load();
}

void EpisodeManager::OnTask(const Task& t, double now_s) {
  if (t.target_object.empty()) throw std::invalid_argument("field target_object is empty");
  if (t.goal_surface.empty()) throw std::invalid_argument("field goal_surface is empty");
  if (episode_ && task_.episode_id == t.episode_id) {
    port_->Report(episode_->report());  // a repeated task: acknowledge with our progress
    Commit(now_s);
    return;
  }
  if (pending_ && task_.episode_id == t.episode_id) return;  // repeated while waiting to start
  if (t.episode_id != task_.episode_id) {
    early_fallbacks_.clear();
    // The estimator resets its belief (and its seq) for a new episode: waiting for a seq of
    // the previous episode would hold every plan request for planner.belief_wait_s.
    belief_seq_ = 0;
    tracked_.clear();
  }
  task_ = t;
  episode_.reset();
  pending_ = true;
  spdlog::info("task {}: bring {} to {}", t.episode_id, t.target_object, t.goal_surface);
  MaybeStart(now_s);
  Commit(now_s);
}

void EpisodeManager::OnPlan(const core::Plan& plan, double now_s) {
  if (episode_) episode_->OnPlan(plan, now_s);
  Commit(now_s);
}

void EpisodeManager::OnActionStatus(int64_t id, const core::ActionResult& r, double now_s) {
  if (episode_) episode_->OnActionStatus(id, r, now_s);
  Commit(now_s);
}

void EpisodeManager::OnObservation(const core::Observation& obs) {
  if (episode_) episode_->OnObservation(obs);
  Commit(last_now_s_);
}

void EpisodeManager::OnBelief(int64_t seq, int64_t last_command_id,
                              const std::vector<std::string>& tracked, double now_s) {
  belief_seq_ = std::max(belief_seq_, seq);
  tracked_.insert(tracked.begin(), tracked.end());
  if (episode_) episode_->OnBelief(seq, last_command_id, now_s);
  MaybeStart(now_s);
  Commit(now_s);
}

void EpisodeManager::OnRobotState(const core::RobotState& robot, double now_s) {
  robot_ = robot;
  if (episode_) episode_->OnRobotState(robot);
  MaybeStart(now_s);
  if (!hold_.empty()) Commit(now_s);  // a start or resume sent something
}

void EpisodeManager::OnLlmFallback(const std::string& what) {
  // The estimator asks for its priors when the task arrives, before it publishes the first
  // belief that lets the episode start: keep those answers for the report.
  if (pending_) {
    if (std::find(early_fallbacks_.begin(), early_fallbacks_.end(), what) == early_fallbacks_.end())
      early_fallbacks_.push_back(what);
  } else if (episode_) {
    episode_->NoteFallback(what);
  }
}

void EpisodeManager::Tick(double now_s) {
  last_now_s_ = now_s;
  if (episode_ && !episode_->finished()) episode_->Tick(now_s);
  // Progress report at a slow rate so late monitors see the state.
  if (episode_ && ++ticks_ % 10 == 0) port_->Report(episode_->report());
  if ((episode_ && !episode_->finished()) || !hold_.empty() || !durable_) Commit(now_s);
}

// Starts a pending task once the robot state and a belief that tracks the target exist.
void EpisodeManager::MaybeStart(double now_s) {
  if (!robot_) return;
  if (resume_ && episode_) {
    resume_ = false;
    spdlog::info("resuming episode {} from {} ({})", task_.episode_id, state_path_,
                 Episode::ToString(episode_->state()));
    episode_->Resume(*robot_, belief_seq_, now_s);
    return;
  }
  if (!pending_ || !tracked_.count(task_.target_object)) return;
  pending_ = false;
  episode_ = std::make_unique<Episode>(cfg_, port_);
  episode_->set_next_command_id(next_command_id_);
  episode_->Start(task_, *robot_, belief_seq_, now_s);
  for (const auto& f : early_fallbacks_) episode_->NoteFallback(f);
  early_fallbacks_.clear();
}

bool EpisodeManager::Save(double now_s) {
  if (!episode_) return true;
  // Command ids run on across tasks with or without persistence: a robot (or the simulator)
  // never runs an id twice, so a reused one would be answered with an old result.
  next_command_id_ = episode_->next_command_id();
  if (state_path_.empty()) return true;
  try {
    core::WriteFileAtomic(state_path_, episode_->Snapshot());
  } catch (const std::exception& e) {
    ++failed_saves_;
    if (durable_) {
      unsaved_since_s_ = last_save_log_s_ = now_s;
      spdlog::error(
          "cannot save episode state: {}; holding what the episode sends until it is saved",
          e.what());
    } else if (now_s - last_save_log_s_ >= 30.0) {
      last_save_log_s_ = now_s;
      spdlog::error("episode state still not saved after {:.0f} s ({} attempts): {}",
                    now_s - unsaved_since_s_, failed_saves_, e.what());
    }
    durable_ = false;
    unsaved_reason_ = e.what();
    return false;
  }
  if (!durable_)
    spdlog::info(
        "episode state saved again after {:.1f} s ({} failed attempts); sending what was held",
        now_s - unsaved_since_s_, failed_saves_);
  durable_ = true;
  failed_saves_ = 0;
  unsaved_reason_.clear();
  return true;
}

void EpisodeManager::Commit(double now_s) {
  last_now_s_ = now_s;
  if (Save(now_s)) {
    hold_.Flush();
  } else {
    hold_.holding = true;
  }
}

std::string EpisodeManager::durability() const {
  if (durable_) return "";
  return "episode state not saved for " +
         std::to_string(static_cast<int>(last_now_s_ - unsaved_since_s_)) + " s (" +
         unsaved_reason_ + "); commands held";
}

void EpisodeManager::Load() {
  std::string text;
  if (state_path_.empty() || !core::ReadFile(state_path_, &text)) return;
  try {
    auto ep = std::make_unique<Episode>(cfg_, port_);
    ep->Restore(text);
    next_command_id_ = ep->next_command_id();
    if (ep->finished()) {
      spdlog::info("last episode in {} had finished; waiting for a task (next command id {})",
                   state_path_, next_command_id_);
      return;
    }
    task_ = {ep->report().episode_id, ep->report().target_object, ep->report().goal_surface,
             ep->report().method, 0};
    episode_ = std::move(ep);
    resume_ = true;
    spdlog::info("restored episode {} from {} ({}): next command id {}", task_.episode_id,
                 state_path_, Episode::ToString(episode_->state()), next_command_id_);
  } catch (const std::exception& e) {
    spdlog::error("{}: unreadable episode state ({}); starting fresh", state_path_, e.what());
  }
}

}  // namespace coco::executor
