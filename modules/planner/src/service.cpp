#include "coco/planner/service.h"

#include <spdlog/spdlog.h>

#include "coco/core/config.h"

namespace coco::planner {

PlanService::PlanService(PlannerConfig cfg, core::CameraConfig camera, core::RobotConfig robot,
                         VisibilityFactory visibility)
    : cfg_(std::move(cfg)),
      camera_(camera),
      robot_(robot),
      make_visibility_(std::move(visibility)) {
  const Domain d = LoadDomain(cfg_.domain_file);
  LoadStreams(cfg_.stream_file, &d);
}

PlanService::~PlanService() = default;

bool PlanService::SetWorld(const core::Household& known) {
  std::string yaml = core::LayoutToYaml(known);
  if (planner_ && yaml == known_yaml_) return false;
  known_ = known;
  known_yaml_ = std::move(yaml);
  planner_.reset();  // it points at the old visibility model
  vis_ = make_visibility_ ? make_visibility_(*known_) : nullptr;
  planner_ = std::make_unique<Planner>(*known_, cfg_, camera_, robot_, vis_.get());
  belief_.reset();
  if (read_belief_) {
    try {
      belief_ = read_belief_(*known_);
    } catch (const std::exception& e) {
      spdlog::warn("held belief does not match the new world ({}); waiting for a new one",
                   e.what());
    }
  }
  spdlog::info("world '{}': {} rooms, {} surfaces", known_->name, known_->rooms.size(),
               known_->surfaces.size());
  status_ = "world " + known_->name;
  return true;
}

void PlanService::SetBelief(BeliefReader read) {
  read_belief_ = std::move(read);
  if (known_) belief_ = read_belief_(*known_);
}

namespace {
bool SameRequest(const core::PlanRequest& a, const core::PlanRequest& b) {
  return a.request_id == b.request_id && a.target_object == b.target_object &&
         a.goal_surface == b.goal_surface && a.belief_seq == b.belief_seq && a.seed == b.seed &&
         a.time_budget_s == b.time_budget_s && a.robot.base.x == b.robot.base.x &&
         a.robot.base.y == b.robot.base.y && a.robot.base.yaw == b.robot.base.yaw &&
         a.robot.head_pan == b.robot.head_pan && a.robot.head_tilt == b.robot.head_tilt &&
         a.robot.head_height_m == b.robot.head_height_m &&
         a.robot.held_object == b.robot.held_object;
}
}  // namespace

void PlanService::Submit(const core::PlanRequest& request, double now_s) {
  if (answered_ && SameRequest(answered_->first, request)) {
    replay_ = answered_->second;  // its plan was lost on the way (or the request duplicated)
    ++replayed_;
    spdlog::info("request {} again: its plan again", request.request_id);
    return;
  }
  if (pending_ && SameRequest(*pending_, request)) return;  // re-sent while it waits
  if (pending_)
    spdlog::warn("request {} replaces unanswered request {}", request.request_id,
                 pending_->request_id);
  pending_ = request;
  pending_since_ = now_s;
}

std::optional<core::Plan> PlanService::Poll(double now_s) {
  if (replay_) {
    std::optional<core::Plan> p;
    p.swap(replay_);
    return p;
  }
  if (!pending_) return std::nullopt;
  // A goal surface the held layout lacks means the request is for a world not received yet.
  const bool world_ok = planner_ && known_->SurfaceIndex(pending_->goal_surface) >= 0;
  const bool fresh = world_ok && belief_ && belief_->seq >= pending_->belief_seq;
  const double waited = now_s - pending_since_;
  if (!world_ok && waited < cfg_.world_wait_s) return std::nullopt;
  if (!fresh && waited < cfg_.belief_wait_s) return std::nullopt;
  if (!world_ok)
    spdlog::warn("request {}: no world with goal surface '{}' within {:.2f} s",
                 pending_->request_id, pending_->goal_surface, cfg_.world_wait_s);
  else if (!fresh)
    spdlog::warn("request {}: belief {} not received within {:.2f} s; planning with {}",
                 pending_->request_id, pending_->belief_seq, cfg_.belief_wait_s,
                 belief_ ? std::to_string(belief_->seq) : std::string("none"));
  const core::PlanRequest req = *pending_;
  pending_.reset();
  core::Plan plan = Answer(req);
  answered_.emplace(req, plan);
  return plan;
}

core::Plan PlanService::Answer(const core::PlanRequest& req) {
  core::Plan out;
  out.request_id = req.request_id;
  out.belief_seq = belief_ ? belief_->seq : 0;
  PlanResult r;
  if (!planner_) {
    r.status = PlanStatus::kInvalidInput;
    r.reason = "no COCO_WORLD received yet";
  } else {
    r = planner_->Solve(req, belief_ ? *belief_ : core::BeliefState{});
  }
  out.status = r.status;
  out.reason = r.reason;
  out.cost = r.total_cost;
  out.planning_time_s = r.planning_time_s;
  out.actions = r.actions;
  spdlog::info("request {}: {} ({} actions, cost {:.2f}, {:.3f} s, belief {}){}{}", req.request_id,
               core::ToString(r.status), r.actions.size(), r.total_cost, r.planning_time_s,
               out.belief_seq, r.reason.empty() ? "" : ": ", r.reason);
  status_ = "last request " + std::to_string(req.request_id) + ": " + core::ToString(r.status);
  return out;
}

}  // namespace coco::planner
