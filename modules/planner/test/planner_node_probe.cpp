// planner_node_probe: drives a running coco_planner over LCM (integration test helper, run by
// planner_node_test.sh inside a private network namespace).
//
// 1. Publishes the HSR apartment's known layout on COCO_WORLD.
// 2. Sends a plan request that asks for belief seq 5 before any belief exists, then publishes
//    belief seq 5 (concentrated on the kitchen table) 0.1 s later: the plan must be made
//    against seq 5 and detect on the table first.
// 3. Sends a request for an unknown goal surface: the answer must be INVALID_INPUT.
// Exit code 0 iff every check passes; failures are printed.
#include <spdlog/spdlog.h>

#include <iostream>
#include <map>
#include <optional>

#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

using namespace coco;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: planner_node_probe <layout.yaml> [lcm-url]\n";
    return 2;
  }
  try {
    core::InitLogging("planner_node_probe", "warn");  // logs on stderr; stdout is the report
    const core::Household known = core::LoadLayout(argv[1]).KnownLayout();
    transport::Bus bus(argc > 2 ? argv[2] : "");
    std::map<int64_t, core::Plan> plans;
    bus.Subscribe<coco_lcm::plan_t>(transport::kPlan, [&](const coco_lcm::plan_t& m) {
      core::Plan p = transport::DecodePlan(m);
      plans[p.request_id] = p;
    });
    auto pump = [&](double seconds, int64_t want) {
      const double end = core::MonotonicSeconds() + seconds;
      while (core::MonotonicSeconds() < end && (want == 0 || !plans.count(want))) bus.Handle(20);
    };
    // The node may still be starting: repeat the world a few times.
    for (int i = 0; i < 10; ++i) {
      bus.Publish(transport::kWorld, transport::EncodeWorld(known, core::NowUtime()));
      pump(0.1, 0);
    }
    core::BeliefState b;
    b.seq = 5;
    core::ObjectBelief ob;
    ob.object = "apple";
    ob.room_prob = {0.1, 0.9};
    ob.surface_given_room = {0.5, 0.5, 1.0};
    ob.surface_visibility.assign(known.surfaces.size(), 0.0);
    for (const auto& s : known.surfaces) {
      core::Particle p;
      p.position = s.box.center;
      p.position.z() = s.box.TopZ() + 0.04;
      p.weight = 1.0;
      ob.particles.push_back({p});
    }
    b.objects.push_back(ob);

    core::PlanRequest req;
    req.request_id = 1;
    req.target_object = "apple";
    req.goal_surface = "coffee_table";
    req.robot.base = known.robot_start;
    req.belief_seq = 5;
    req.time_budget_s = 10.0;
    req.seed = 3;
    bus.Publish(transport::kPlanRequest, transport::EncodePlanRequest(req, core::NowUtime()));
    pump(0.1, 0);
    int failures = 0;
    auto check = [&](bool ok, const std::string& what) {
      if (!ok) {
        std::cerr << "FAIL: " << what << "\n";
        ++failures;
      }
    };
    check(!plans.count(1), "request 1 answered before its belief arrived");
    bus.Publish(transport::kBelief, transport::EncodeBelief(b, known, core::NowUtime()));
    pump(15.0, 1);
    check(plans.count(1) == 1, "no plan for request 1");
    if (plans.count(1)) {
      const core::Plan& p = plans[1];
      check(p.status == core::PlanStatus::kSolved, "request 1 not solved: " + p.reason);
      check(p.belief_seq == 5, "request 1 planned against belief " + std::to_string(p.belief_seq));
      check(p.planning_time_s > 0.0, "planning_time_s not set");
      const core::Action* d = nullptr;
      for (const auto& a : p.actions)
        if (a.kind == core::ActionKind::kDetect && !d) d = &a;
      check(d && d->surface == "table", "first detect is not on the kitchen table");
      check(!p.actions.empty() && p.actions[0].kind == core::ActionKind::kMoveBase &&
                p.actions[0].path.size() >= 2,
            "plan does not start with a base move with a path");
    }
    req.request_id = 2;
    req.goal_surface = "sofa";
    bus.Publish(transport::kPlanRequest, transport::EncodePlanRequest(req, core::NowUtime()));
    pump(5.0, 2);
    check(plans.count(2) && plans[2].status == core::PlanStatus::kInvalidInput,
          "request 2 (unknown goal surface) not answered INVALID_INPUT");
    if (failures == 0) std::cout << "planner_node_probe: all checks passed\n";
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "planner_node_probe: " << e.what() << "\n";
    return 1;
  }
}
