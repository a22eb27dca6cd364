// coco_run_task: sends a fetch task to coco_executor and narrates the episode for a person:
// each plan, each action and its outcome, each detect result and the top of the belief,
// a top-down PNG of the belief per step, and one final line
//   episode: success=1 replans=N detects=M planning_s=X execution_s=Y
// --forget clears the estimator's household memory first (alone: only that).
// Exit code: 0 success, 1 episode failed, 2 bad usage, 3 timeout (coco/core/cli.h).
// --load-layout (simulator only): first asks coco_sim to load --layout's household
// (COCO_SIM_SCENARIO) and waits for its answer, so a running stack gets a new household.
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "coco/core/util.h"
#include "coco/executor/narrator.h"
#include "coco/render/render.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/memory_command_t.hpp"
#include "coco_lcm/memory_t.hpp"
#include "coco_lcm/task_t.hpp"

int main(int argc, char** argv) {
  CLI::App app{"coco_run_task: run one fetch episode and narrate it"};
  std::string url, target, goal, episode_id, artifacts;
  double timeout_s = 900;
  int replan_limit = 0;
  std::string layout;
  app.add_option("--layout", layout, "layout file: its task gives --target/--goal defaults")
      ->check(CLI::ExistingFile);
  app.add_option("--target", target, "object to fetch");
  app.add_option("--goal", goal, "surface to put it on");
  app.add_option("--episode-id", episode_id, "episode id (default: target-goal-time)");
  app.add_option("--replan-limit", replan_limit, "override executor.replan_limit");
  app.add_option("--timeout-s", timeout_s, "give up after this wall time [s]");
  app.add_option("--artifacts", artifacts, "directory for per-step belief PNGs (\"\" = none)");
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  bool load_layout = false;
  app.add_flag("--load-layout", load_layout,
               "simulator only: have coco_sim load --layout's household before the task");
  bool forget = false;
  app.add_flag("--forget", forget,
               "clear the estimator's household memory first (alone: only that, no task)");
  COCO_CLI_PARSE(app, argc, argv);
  if (load_layout && layout.empty()) {
    std::cerr << "coco_run_task: --load-layout: needs --layout (--help lists the options)"
              << std::endl;
    return 2;
  }
  if (!layout.empty()) {
    try {
      const coco::core::Household h = coco::core::LoadLayout(layout);
      if (target.empty()) target = h.task.target;
      if (goal.empty()) goal = h.task.goal_surface;
      // The robot fetches an object class (what the detector reports), not an instance name:
      // a target no look can report would search until the replan limit.
      const auto& cls = h.object_classes;
      if (!cls.empty() && !target.empty() &&
          std::find(cls.begin(), cls.end(), target) == cls.end()) {
        std::string all;
        for (const auto& c : cls) all += (all.empty() ? "" : ", ") + c;
        std::cerr << "coco_run_task: --target: '" << target << "' is not an object class of "
                  << layout << " (object_classes: " << all << ")" << std::endl;
        return 2;
      }
      if (!goal.empty() && h.SurfaceIndex(goal) < 0) {
        std::cerr << "coco_run_task: --goal: '" << goal << "' is not a surface of " << layout
                  << std::endl;
        return 2;
      }
    } catch (const std::exception& e) {
      std::cerr << "coco_run_task: " << e.what() << std::endl;
      return coco::core::ExitCodeFor(e);
    }
  }
  const bool task_given = !target.empty() || !goal.empty() || !layout.empty();
  if (forget && !task_given) {  // only forget: until the estimator says its memory is empty
    try {
      coco::core::InitLogging("coco_run_task", "warn");
      coco::transport::Bus bus(url);
      coco::transport::Loop loop(&bus);
      int exit_code = 3;
      bus.Subscribe<coco_lcm::memory_t>(coco::transport::kMemory, [&](const coco_lcm::memory_t& m) {
        if (m.entries != 0) return;
        std::cout << "memory: forgotten (" << m.layout << ": 0 entries)" << std::endl;
        exit_code = 0;
        loop.Stop();
      });
      const double start = coco::core::MonotonicSeconds();
      auto send = [&] {
        coco_lcm::memory_command_t c;
        c.utime = coco::core::NowUtime();
        c.command = coco_lcm::memory_command_t::FORGET;
        c.reason = "coco_run_task --forget";
        bus.Publish(coco::transport::kMemoryCommand, c);
        if (coco::core::MonotonicSeconds() - start > std::min(timeout_s, 30.0)) {
          std::cout << "memory: no estimator answered within " << std::min(timeout_s, 30.0) << " s"
                    << std::endl;
          loop.Stop();
        }
      };
      send();
      loop.AddTimer(1.0, send);
      loop.Run();
      return exit_code;
    } catch (const std::exception& e) {
      std::cerr << "coco_run_task: " << e.what() << std::endl;
      return coco::core::ExitCodeFor(e);
    }
  }
  if (target.empty() || goal.empty()) {
    std::cerr << "coco_run_task: give --target and --goal, or a --layout with a task" << std::endl;
    return 2;
  }
  if (episode_id.empty())
    episode_id = target + "-" + goal + "-" + std::to_string(coco::core::NowUtime() / 1000000);
  try {
    coco::core::InitLogging("coco_run_task", "warn");
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::executor::Narrator narrator(target, artifacts, &std::cout);
    // Ground truth (from --layout) is drawn for the person watching; the robot never sees it.
    std::optional<coco::core::Household> truth;
    if (!layout.empty()) {
      truth = coco::core::LoadLayout(layout);
      narrator.OnWorld(truth->KnownLayout());  // names for beliefs that beat COCO_WORLD here
    }
    coco::render::RenderOptions ropt;
    std::optional<coco::core::MemorySummary> memory;  // COCO_MEMORY, drawn with the belief
    narrator.set_renderer([&](const coco::core::Household& known,
                              const coco::core::RobotState& robot,
                              const coco::core::BeliefState& belief, const std::string& object,
                              const std::string& path) {
      coco::render::SavePng(coco::render::Render(truth ? *truth : known, ropt, &robot, &belief,
                                                 object, memory ? &*memory : nullptr),
                            path);
    });
    int exit_code = 3;  // timeout, unless an episode report comes
    bool acknowledged = false;
    using namespace coco::transport;
    bus.Subscribe<coco_lcm::world_layout_t>(
        kWorld, [&](const coco_lcm::world_layout_t& m) { narrator.OnWorld(DecodeWorld(m)); });
    bus.Subscribe<coco_lcm::robot_state_t>(kRobotState, [&](const coco_lcm::robot_state_t& m) {
      narrator.OnRobotState(DecodeRobotState(m));
    });
    bus.Subscribe<coco_lcm::plan_t>(
        kPlan, [&](const coco_lcm::plan_t& m) { narrator.OnPlan(DecodePlan(m)); });
    bus.Subscribe<coco_lcm::action_command_t>(kActionCommand,
                                              [&](const coco_lcm::action_command_t& m) {
                                                narrator.OnCommand(m.command_id, DecodeAction(m));
                                              });
    bus.Subscribe<coco_lcm::action_status_t>(
        kActionStatus, [&](const coco_lcm::action_status_t& m) {
          narrator.OnStatus(m.command_id, DecodeActionStatus(m));
        });
    bus.Subscribe<coco_lcm::observation_t>(kObservation, [&](const coco_lcm::observation_t& m) {
      narrator.OnObservation(DecodeObservation(m));
    });
    bus.Subscribe<coco_lcm::memory_t>(kMemory, [&](const coco_lcm::memory_t& m) {
      memory = DecodeMemory(m);
      if (acknowledged) narrator.OnMemory(*memory);
    });
    bus.Subscribe<coco_lcm::belief_t>(kBelief, [&](const coco_lcm::belief_t& m) {
      if (narrator.world()) narrator.OnBelief(DecodeBelief(m, *narrator.world()));
    });
    bus.Subscribe<coco_lcm::episode_report_t>(
        kEpisodeReport, [&](const coco_lcm::episode_report_t& m) {
          if (m.episode_id != episode_id) return;
          acknowledged = true;
          const coco::core::EpisodeReport r = DecodeEpisodeReport(m);
          if (r.finished) {
            narrator.OnFinished(r);
            exit_code = r.success ? 0 : 1;
            loop.Stop();
          }
        });
    coco_lcm::task_t task;
    task.episode_id = episode_id;
    task.target_object = target;
    task.goal_surface = goal;
    task.replan_limit = replan_limit;
    const double start = coco::core::MonotonicSeconds();
    // The household first (if asked): the task goes out only once coco_sim has loaded it and
    // published its COCO_WORLD, so every node sees the new world before the task.
    bool household_ready = !load_layout;
    coco::transport::SimScenario scenario;
    scenario.request_id = coco::core::NowUtime();
    scenario.layout_path = std::filesystem::absolute(layout).string();
    if (load_layout) {
      bus.Subscribe<coco_lcm::sim_scenario_t>(
          kSimScenarioStatus, [&](const coco_lcm::sim_scenario_t& m) {
            const coco::transport::SimScenario a = DecodeSimScenario(m);
            if (a.request_id != scenario.request_id || household_ready || exit_code != 3) return;
            if (a.status != coco::transport::SimScenario::Status::kLoaded) {
              std::cout << "episode: household not loaded: " << a.reason << std::endl;
              exit_code = 1;
              loop.Stop();
              return;
            }
            household_ready = true;
            std::cout << "household " << a.layout_name << " loaded (" << scenario.layout_path << ")"
                      << std::endl;
            task.utime = coco::core::NowUtime();
            bus.Publish(kTask, task);
          });
    }
    auto send = [&] {
      if (!household_ready) {
        bus.Publish(kSimScenario, EncodeSimScenario(scenario, coco::core::NowUtime()));
      } else if (!acknowledged) {
        task.utime = coco::core::NowUtime();
        bus.Publish(kTask, task);
      }
      if (coco::core::MonotonicSeconds() - start > timeout_s) {
        std::cout << "episode: timeout after " << timeout_s << " s" << std::endl;
        loop.Stop();
      }
    };
    if (forget) {  // before the task: the estimator forgets, then the task starts fresh
      coco_lcm::memory_command_t c;
      c.utime = coco::core::NowUtime();
      c.command = coco_lcm::memory_command_t::FORGET;
      c.reason = "coco_run_task --forget";
      for (int i = 0; i < 3; ++i) bus.Publish(kMemoryCommand, c);  // LCM is lossy: more than once
    }
    send();
    loop.AddTimer(1.0, send);
    std::cout << "task " << episode_id << ": bring the " << target << " to the " << goal
              << std::endl;
    loop.Run();
    return exit_code;
  } catch (const std::exception& e) {
    std::cerr << "coco_run_task: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
