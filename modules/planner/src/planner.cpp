#include "coco/planner/planner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "coco/core/util.h"
#include "coco/planner/focused.h"
#include "coco/planner/task_export.h"
#include "plan_actions.h"
#include "streams.h"

namespace coco::planner {
namespace {

Heuristic ParseHeuristic(const std::string& s) {
  if (s == "hadd") return Heuristic::kHAdd;
  if (s == "hmax") return Heuristic::kHMax;
  if (s == "blind") return Heuristic::kBlind;
  return Heuristic::kHff;
}

// planner.export_dir: domain.pddl, req<id>.problem.pddl, req<id>.plan, req<id>.json. A write
// that fails is logged, not thrown: the plan is still answered.
void WriteExport(const std::string& dir, const PlanRequest& req, const PlanResult& res,
                 const TaskExport& t, const TaskExport& searched) {
  char stem[64];
  std::snprintf(stem, sizeof(stem), "req%04lld", static_cast<long long>(req.request_id));
  const std::filesystem::path base(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream f(base / name, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f) spdlog::error("planner.export_dir: cannot write {}", (base / name).string());
  };
  write("domain.pddl", t.domain);
  write(std::string(stem) + ".problem.pddl", t.problem);
  write(std::string(stem) + ".plan", WritePlan(t.plan, t.plan_cost));
  if (!searched.plan.empty()) {
    write(std::string(stem) + ".search.problem.pddl", searched.problem);
    write(std::string(stem) + ".search.plan", WritePlan(searched.plan, searched.plan_cost));
  }
  std::string reason;
  for (char c : res.reason) reason += (c == '"' || c == '\\') ? '\'' : c;
  char meta[1024];
  std::snprintf(
      meta, sizeof(meta),
      "{\"request_id\": %lld, \"seed\": %llu, \"status\": \"%s\", \"reason\": \"%s\", "
      "\"actions\": %zu, \"plan_cost\": %lld, \"total_cost\": %.9g, "
      "\"cost_scale\": %g, \"planning_time_s\": %.9g, \"search_s\": %.9g, "
      "\"ground_s\": %.9g, \"iterations\": %d, \"stream_calls\": %d, "
      "\"objects\": %d, \"facts\": %d, \"cost_values\": %d, \"ground_actions\": %d, "
      "\"search_plan_cost\": %lld, \"search_objects\": %d, \"search_ground_actions\": %d}\n",
      static_cast<long long>(req.request_id), static_cast<unsigned long long>(req.seed),
      core::ToString(res.status), reason.c_str(), res.actions.size(),
      static_cast<long long>(t.plan_cost), res.total_cost, kExportCostScale, res.planning_time_s,
      res.search_s, res.ground_s, res.iterations, res.stream_calls, t.num_objects, t.num_facts,
      t.num_cost_values, t.num_actions, static_cast<long long>(searched.plan_cost),
      searched.num_objects, searched.num_actions);
  write(std::string(stem) + ".json", meta);
}

}  // namespace

Planner::Planner(const core::Household& known, const PlannerConfig& config,
                 const core::CameraConfig& camera, const core::RobotConfig& robot,
                 core::VisibilityModel* visibility)
    : known_(known), cfg_(config), cam_(camera), robot_(robot), vis_(visibility) {
  domain_ = LoadDomain(cfg_.domain_file);
  streams_ = LoadStreams(cfg_.stream_file, &domain_);
  CheckDomainActions(domain_);
  for (const char* f : {"detectcost", "movecost"})
    if (!domain_.functions.count(f))
      throw PddlError(domain_.source + ": the planner needs function '" + f + "'");
  for (const auto& spec : kStreams) {
    const StreamDecl* s = streams_.Find(spec.name);
    if (!s) throw PddlError(cfg_.stream_file + ": the planner needs stream '" + spec.name + "'");
    if (s->inputs.size() != spec.inputs || s->outputs.size() != spec.outputs)
      throw PddlError(cfg_.stream_file + ": stream '" + spec.name + "' must have " +
                      std::to_string(spec.inputs) + " inputs and " + std::to_string(spec.outputs) +
                      " outputs (the planner reads them by position)");
  }
  for (const auto& s : streams_.streams) KindOf(s.name);
  heuristic_ = ParseHeuristic(cfg_.heuristic);
  if (!cfg_.export_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(cfg_.export_dir, ec);
    if (ec || !std::filesystem::is_directory(cfg_.export_dir))
      throw std::runtime_error("planner.export_dir: cannot create folder '" + cfg_.export_dir +
                               "': " + ec.message());
  }
  world_ =
      std::make_unique<CollisionWorld>(known_, cfg_.robot_height_m, robot_.drive_over_height_m);
  MotionOptions mo;
  mo.radius_m = robot_.base_radius_m + cfg_.clearance_m;
  mo.footprint_radius_m = robot_.base_radius_m;
  mo.step_m = cfg_.collision_step_m;
  mo.planner = cfg_.motion_planner;
  mo.max_time_s = cfg_.motion_time_s;
  geodesic_ = std::make_unique<GeodesicMap>(*world_, cfg_.geodesic_cell_m, robot_.base_radius_m);
  motion_ =
      std::make_unique<BaseMotionPlanner>(*world_, mo, cfg_.grid_paths ? geodesic_.get() : nullptr);
  SeedOmplOnce(static_cast<uint64_t>(cfg_.ompl_seed));
}

Planner::~Planner() = default;

PlanResult Planner::Solve(const PlanRequest& req, const core::BeliefState& belief) {
  const double t0 = core::MonotonicSeconds();
  PlanResult res;
  auto invalid = [&](const std::string& why) {
    res.status = PlanStatus::kInvalidInput;
    res.reason = why;
    res.planning_time_s = core::MonotonicSeconds() - t0;
    return res;
  };
  const core::Household& h = known_;
  // Views must look past the objects seen so far (the estimator's occluders): a view whose
  // line of sight a cereal box blocked is not proposed again.
  if (vis_) vis_->SetDynamicOccluders(belief.occluders);
  const int goal_s = h.SurfaceIndex(req.goal_surface);
  if (goal_s < 0) return invalid("goal surface '" + req.goal_surface + "' is not in the layout");
  if (req.target_object.empty()) return invalid("no target object");
  const bool holding = !req.robot.held_object.empty();
  if (holding && req.robot.held_object != req.target_object)
    return invalid("robot holds '" + req.robot.held_object + "', not the target '" +
                   req.target_object + "'");
  const core::ObjectBelief* bel = belief.Find(req.target_object);
  if (!holding) {
    if (!bel) return invalid("belief has no entry for target '" + req.target_object + "'");
    if (bel->room_prob.size() != h.rooms.size() ||
        bel->surface_given_room.size() != h.surfaces.size())
      return invalid("belief for '" + req.target_object + "' has " +
                     std::to_string(bel->room_prob.size()) + " rooms and " +
                     std::to_string(bel->surface_given_room.size()) + " surfaces; the layout has " +
                     std::to_string(h.rooms.size()) + " and " + std::to_string(h.surfaces.size()));
    if (!bel->particles.empty() && bel->particles.size() != h.surfaces.size())
      return invalid("belief particles for '" + req.target_object +
                     "' are not one list per surface");
    if (bel->found &&
        (bel->found_surface < 0 || bel->found_surface >= static_cast<int>(h.surfaces.size())))
      return invalid("belief says found but found_surface is out of range");
  }
  const Eigen::Vector2d start = req.robot.base.xy();
  if (!world_->Free(start, robot_.base_radius_m))
    return invalid("robot start (" + std::to_string(start.x()) + ", " + std::to_string(start.y()) +
                   ") is in collision or outside the household");

  const double budget = req.time_budget_s > 0 ? req.time_budget_s : cfg_.default_time_budget_s;
  const double deadline = t0 + budget;
  const int64_t ompl_before = motion_->num_ompl_calls();
  FetchStreams ev(h, cfg_, cam_, robot_, vis_, *world_, *motion_, geodesic_.get(), bel,
                  req.robot.base, req.seed, deadline);
  ev.goal_surface = goal_s;
  ObjectTable objects;
  std::vector<Fact> init;
  const int item = objects.Add("item");
  ev.At(item).kind = Payload::kItem;
  init.push_back({"isitem", {item}});
  std::vector<int> room_obj, surf_obj;
  for (size_t r = 0; r < h.rooms.size(); ++r) {
    room_obj.push_back(objects.Add("r" + std::to_string(r)));
    ev.At(room_obj.back()).kind = Payload::kRoom;
    ev.At(room_obj.back()).index = static_cast<int>(r);
    init.push_back({"isroom", {room_obj.back()}});
  }
  for (size_t s = 0; s < h.surfaces.size(); ++s) {
    surf_obj.push_back(objects.Add("s" + std::to_string(s)));
    ev.At(surf_obj.back()).kind = Payload::kSurface;
    ev.At(surf_obj.back()).index = static_cast<int>(s);
    init.push_back({"issurf", {surf_obj.back()}});
    init.push_back({"inroom", {surf_obj.back(), room_obj[h.RoomOfSurface(static_cast<int>(s))]}});
  }
  const int q0 = objects.Add("q_start");
  ev.SetConf(q0, req.robot.base);
  ev.At(q0).role = Payload::kStart;
  init.push_back({"bconf", {q0}});
  init.push_back({"atbconf", {q0}});
  init.push_back({"placeable", {item, surf_obj[goal_s]}});
  if (holding) {
    const int g0 = objects.Add("g_held");
    ev.At(g0).kind = Payload::kGrasp;
    init.push_back({"grasp", {item, g0}});
    init.push_back({"holding", {item, g0}});
    init.push_back({"found", {item}});
  } else {
    init.push_back({"handempty", {}});
    if (bel->found) {
      const int pf = objects.Add("p_found");
      Payload& p = ev.At(pf);
      p.kind = Payload::kPoint;
      p.index = bel->found_surface;
      p.point = bel->found_position;
      p.anchor = p.point.head<2>();
      const int sf = surf_obj[bel->found_surface];
      init.push_back({"found", {item}});
      init.push_back({"pose", {item, pf, sf}});
      init.push_back({"atposeb", {item, pf}});
      init.push_back({"supported", {item, pf, sf}});
      init.push_back({"at", {item, sf}});
    } else {
      for (size_t s = 0; s < h.surfaces.size(); ++s)
        if (bel->SurfaceJoint(h, static_cast<int>(s)) > 0.0)
          init.push_back({"searchable", {item, surf_obj[s]}});
    }
  }
  const std::vector<Fact> goal{{"at", {item, surf_obj[goal_s]}}};

  FocusedOptions fo;
  fo.search.heuristic = heuristic_;
  fo.search.weight = cfg_.search_weight;
  fo.max_level = cfg_.max_optimistic_level;
  fo.max_failures = cfg_.stream_max_failures;
  fo.max_fruitless = cfg_.stream_max_fruitless;
  fo.max_iterations = cfg_.max_iterations;
  fo.cost_slack = cfg_.cost_slack;
  fo.deadline_s = deadline;
  FocusedSolver solver(domain_, streams_, &objects, &ev);
  const FocusedResult fr = solver.Solve(init, goal, fo);
  res.iterations = fr.iterations;
  res.stream_calls = fr.stream_calls;
  res.stream_failures = fr.stream_failures;
  res.search_s = fr.search_s;
  res.ground_s = fr.ground_s;
  res.ompl_calls = motion_->num_ompl_calls() - ompl_before;
  // The task as PDDL (planner.export_dir), written after the clock stops.
  auto finish = [&]() {
    res.planning_time_s = core::MonotonicSeconds() - t0;
    if (!cfg_.export_dir.empty()) {
      const CostFunction cost = [&ev](const std::string& fn, const std::vector<int>& args) {
        return ev.Cost(fn, args);
      };
      WriteExport(
          cfg_.export_dir, req, res,
          ExportTask(domain_, objects, solver.real_facts(), goal, cost, fr.plan, "coco-request"),
          ExportTask(domain_, objects, solver.searched_facts(), goal, cost, solver.searched_plan(),
                     "coco-search", true));
    }
    return res;
  };
  if (fr.status != SearchStatus::kSolved) {
    res.status = fr.status == SearchStatus::kTimeout ? PlanStatus::kTimeout : PlanStatus::kNoPlan;
    res.reason = fr.reason;
    return finish();
  }
  res.status = PlanStatus::kSolved;
  res.reason = fr.reason;  // "" or why the search stopped early with its best plan
  res.total_cost = fr.cost;
  const std::function<const Payload&(int)> at = [&ev](int id) -> const Payload& {
    return ev.At(id);
  };
  for (const auto& step : fr.plan)
    res.actions.push_back(StepAction(domain_.actions[step.schema].name, step.args, step.cost, at, h,
                                     req.target_object, bel));
  return finish();
}

}  // namespace coco::planner
