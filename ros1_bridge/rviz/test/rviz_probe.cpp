// coco_rviz_probe: checks coco_rviz's topics against the LCM messages they are drawn from, while
// a task runs (tests/ros/hsr_rviz_test.sh).
//
//   coco_rviz_probe [--hsr-config config/hsr.yaml] [--timeout-s 120] [--min-beliefs 2]
//                   [--min-detections 1] [--min-plans 1]
//
// Every marker must be in frames.map. A belief MarkerArray is matched to the LCM belief whose
// probabilities its bar heights give; then: one bar and one label per surface of the layout, the
// tallest bar on the most believed surface (computed here from room_prob x surface_given_room),
// each bar on its surface's top, each label "<surface>\n<percent>" within rounding of the
// belief, and one particle point per particle of the belief summary. Detection arrays are
// matched to observations (count and positions), paths to plans (the move_base waypoints in
// order). Exit 0 once enough distinct beliefs, detections and plans are matched (and a world
// array was seen); 1 at the first wrong array, or on timeout, naming what is missing.
#include <CLI/CLI.hpp>

#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <cmath>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "nav_msgs/Path.h"
#include "visualization_msgs/MarkerArray.h"

namespace {

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;
namespace core = coco::core;
namespace transport = coco::transport;

struct Probe {
  coco::ros1_bridge::HsrConfig hsr;
  std::optional<core::Household> known;
  std::deque<coco_lcm::belief_t> beliefs;  // newest last
  std::deque<core::Observation> observations;
  std::deque<core::Plan> plans;
  std::string target;
  std::set<int64_t> belief_seqs;
  int belief_arrays = 0, unmatched_beliefs = 0, detection_arrays = 0, detections_seen = 0;
  int unmatched_detections = 0, paths = 0, unmatched_paths = 0, world_arrays = 0, views = 0;
  std::string error;  // first failed check

  void Fail(const std::string& what) {
    if (error.empty()) error = what;
  }

  bool Frames(const MarkerArray& a, const std::string& topic) {
    if (a.markers.empty() || a.markers[0].action != Marker::DELETEALL) {
      Fail(topic + ": the array does not start with DELETEALL");
      return false;
    }
    for (const Marker& m : a.markers)
      if (m.header.frame_id != hsr.frames.map) {
        Fail(topic + ": marker " + m.ns + "/" + std::to_string(m.id) + " in frame '" +
             m.header.frame_id + "', expected '" + hsr.frames.map + "'");
        return false;
      }
    return true;
  }

  static std::map<int, const Marker*> Ns(const MarkerArray& a, const std::string& ns) {
    std::map<int, const Marker*> out;
    for (const Marker& m : a.markers)
      if (m.ns == ns && m.action == Marker::ADD) out[m.id] = &m;
    return out;
  }

  void OnBelief(const MarkerArray& a) {
    const std::string topic = hsr.rviz.belief_topic;
    if (!Frames(a, topic) || !known) return;
    const auto bars = Ns(a, "bars"), labels = Ns(a, "labels"), particles = Ns(a, "particles");
    const int n = static_cast<int>(known->surfaces.size());
    if (static_cast<int>(bars.size()) != n || static_cast<int>(labels.size()) != n) {
      return Fail(topic + ": " + std::to_string(bars.size()) + " bars and " +
                  std::to_string(labels.size()) + " labels for " + std::to_string(n) + " surfaces");
    }
    for (int s = 0; s < n; ++s)
      if (!bars.count(s) || !labels.count(s))
        return Fail(topic + ": no bar/label id " + std::to_string(s));
    const auto& rc = hsr.rviz;
    std::vector<double> p_bar(n);
    for (int s = 0; s < n; ++s)
      p_bar[s] = (bars.at(s)->scale.z - rc.bar_min_height_m) / rc.bar_max_height_m;
    // The LCM belief these bars were drawn from (newest first).
    for (auto it = beliefs.rbegin(); it != beliefs.rend(); ++it) {
      core::BeliefState b;
      try {
        b = transport::DecodeBelief(*it, *known);
      } catch (const std::exception&) {
        continue;
      }
      const std::string want = rc.object.empty() ? target : rc.object;
      const core::ObjectBelief* o = b.Find(want);
      if (!o && !b.objects.empty()) o = &b.objects.front();
      if (!o) continue;
      std::vector<double> p(n);
      bool same = true;
      for (int s = 0; s < n; ++s) {
        p[s] = o->room_prob.at(known->RoomOfSurface(s)) * o->surface_given_room.at(s);
        if (std::abs(std::clamp(p[s], 0.0, 1.0) - p_bar[s]) > 1e-9) same = false;
      }
      if (!same) continue;
      ++belief_arrays;
      CheckBelief(a, bars, labels, particles, *o, p, b.seq);
      return;
    }
    ++unmatched_beliefs;
  }

  void CheckBelief(const MarkerArray& a, const std::map<int, const Marker*>& bars,
                   const std::map<int, const Marker*>& labels,
                   const std::map<int, const Marker*>& particles, const core::ObjectBelief& o,
                   const std::vector<double>& p, int64_t seq) {
    const std::string topic = hsr.rviz.belief_topic + " (belief seq " + std::to_string(seq) + ")";
    const int n = static_cast<int>(p.size());
    int tallest = 0, best = 0;
    for (int s = 1; s < n; ++s) {
      if (bars.at(s)->scale.z > bars.at(tallest)->scale.z) tallest = s;
      if (p[s] > p[best]) best = s;
    }
    if (p[tallest] != p[best]) {
      return Fail(topic + ": tallest bar on '" + known->surfaces[tallest].name + "' (" +
                  std::to_string(p[tallest]) + ") but the most believed surface is '" +
                  known->surfaces[best].name + "' (" + std::to_string(p[best]) + ")");
    }
    for (int s = 0; s < n; ++s) {
      const core::Surface& sf = known->surfaces[s];
      const Marker& bar = *bars.at(s);
      if (bar.type != Marker::CYLINDER ||
          std::abs(bar.pose.position.x - sf.box.center.x()) > 1e-9 ||
          std::abs(bar.pose.position.y - sf.box.center.y()) > 1e-9 ||
          std::abs(bar.pose.position.z - 0.5 * bar.scale.z - sf.box.TopZ()) > 1e-9)
        return Fail(topic + ": the bar of '" + sf.name + "' is not a cylinder on its top face");
      const std::string& text = labels.at(s)->text;
      const std::string head = sf.name + "\n";
      if (text.compare(0, head.size(), head) != 0 || text.back() != '%')
        return Fail(topic + ": label of '" + sf.name + "' is '" + text + "'");
      const double pct = std::atof(text.substr(head.size()).c_str());
      const bool one_decimal = text.find('.', head.size()) != std::string::npos;
      if (std::abs(pct - 100.0 * p[s]) > (one_decimal ? 0.05 : 0.5) + 1e-9)
        return Fail(topic + ": label of '" + sf.name + "' says " + text.substr(head.size()) +
                    ", belief " + std::to_string(100.0 * p[s]) + "%");
    }
    size_t want = 0;
    for (const auto& per : o.particles) want += per.size();
    const size_t got = particles.count(0) ? particles.at(0)->points.size() : 0;
    if (!particles.count(0) || particles.at(0)->type != Marker::POINTS || got != want ||
        particles.at(0)->colors.size() != got)
      return Fail(topic + ": " + std::to_string(got) + " particle points, belief has " +
                  std::to_string(want));
    if (belief_seqs.insert(seq).second) {
      spdlog::info(
          "belief seq {} ('{}'): {} bars and labels, tallest on the most believed '{}' "
          "({:.1f}%, {:.3f} m), {} particle points, {} markers in '{}'",
          seq, o.object, n, known->surfaces[best].name, 100.0 * p[best], bars.at(tallest)->scale.z,
          got, a.markers.size(), hsr.frames.map);
    }
  }

  void OnDetections(const MarkerArray& a) {
    const std::string topic = hsr.rviz.detections_topic;
    if (!Frames(a, topic)) return;
    const auto spheres = Ns(a, "detections"), labels = Ns(a, "detection_labels"),
               look = Ns(a, "look");
    if (spheres.size() != labels.size() || look.size() != 1 ||
        look.begin()->second->points.size() != 16)
      return Fail(topic + ": " + std::to_string(spheres.size()) + " detections, " +
                  std::to_string(labels.size()) + " labels, " + std::to_string(look.size()) +
                  " camera frustum(s) of 16 points");
    for (auto it = observations.rbegin(); it != observations.rend(); ++it) {
      if (it->detections.size() != spheres.size()) continue;
      bool same = true;
      for (size_t i = 0; i < spheres.size() && same; ++i) {
        const auto m = spheres.find(static_cast<int>(i));
        same = m != spheres.end() &&
               std::abs(m->second->pose.position.x - it->detections[i].position.x()) < 1e-9 &&
               std::abs(m->second->pose.position.y - it->detections[i].position.y()) < 1e-9 &&
               std::abs(m->second->pose.position.z - it->detections[i].position.z()) < 1e-9 &&
               labels.at(static_cast<int>(i))->text.rfind(it->detections[i].object_class, 0) == 0;
      }
      if (!same) continue;
      ++detection_arrays;
      detections_seen += static_cast<int>(spheres.size());
      spdlog::info("detections of command {}: {} sphere(s) + label(s) at the observed positions",
                   it->command_id, spheres.size());
      return;
    }
    ++unmatched_detections;
  }

  void OnPath(const nav_msgs::Path& path) {
    const std::string topic = hsr.rviz.plan_topic;
    if (path.header.frame_id != hsr.frames.map)
      return Fail(topic + ": path in frame '" + path.header.frame_id + "'");
    for (const auto& ps : path.poses)
      if (ps.header.frame_id != hsr.frames.map)
        return Fail(topic + ": a pose in '" + ps.header.frame_id + "'");
    for (auto it = plans.rbegin(); it != plans.rend(); ++it) {
      std::vector<core::Pose2> want;
      for (const auto& act : it->actions)
        if (act.kind == core::ActionKind::kMoveBase)
          for (const auto& w : act.path)
            if (want.empty() || want.back().x != w.x || want.back().y != w.y ||
                want.back().yaw != w.yaw)
              want.push_back(w);
      if (want.size() != path.poses.size()) continue;
      bool same = true;
      for (size_t i = 0; i < want.size() && same; ++i)
        same = std::abs(path.poses[i].pose.position.x - want[i].x) < 1e-9 &&
               std::abs(path.poses[i].pose.position.y - want[i].y) < 1e-9;
      if (!same) continue;
      ++paths;
      spdlog::info("plan of request {}: path of {} poses = its move_base waypoints", it->request_id,
                   want.size());
      return;
    }
    ++unmatched_paths;
  }

  void OnPlanMarkers(const MarkerArray& a) {
    if (!Frames(a, hsr.rviz.plan_markers_topic)) return;
    const auto view = Ns(a, "view");
    if (view.count(0)) {
      if (view.at(0)->type != Marker::LINE_LIST || view.at(0)->points.size() != 16)
        return Fail(hsr.rviz.plan_markers_topic + ": the view frustum is not 16 points");
      ++views;
    }
  }

  void OnWorld(const MarkerArray& a) {
    if (!Frames(a, hsr.rviz.world_topic) || !known) return;
    if (Ns(a, "surfaces").size() != known->surfaces.size() ||
        Ns(a, "rooms").size() != known->rooms.size())
      return Fail(hsr.rviz.world_topic + ": surface/room counts differ from the layout");
    ++world_arrays;
  }

  std::string Summary() const {
    std::ostringstream s;
    s << belief_seqs.size() << " beliefs matched (" << belief_arrays << " arrays, "
      << unmatched_beliefs << " not matched yet), " << detection_arrays << " detection arrays ("
      << detections_seen << " detections, " << unmatched_detections << " not matched), " << paths
      << " plan paths (" << unmatched_paths << " not matched), " << views << " next-detect views, "
      << world_arrays << " world arrays";
    return s.str();
  }
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "coco_rviz_probe",
            ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  CLI::App app{"coco_rviz_probe: checks coco_rviz's topics against the LCM side"};
  std::string hsr_path = "config/hsr.yaml", url;
  double timeout_s = 120.0;
  int min_beliefs = 2, min_detections = 1, min_plans = 1;
  app.add_option("--hsr-config", hsr_path, "frames and the rviz section");
  app.add_option("--timeout-s", timeout_s, "give up after this long");
  app.add_option("--min-beliefs", min_beliefs, "distinct belief seqs to match");
  app.add_option("--min-detections", min_detections, "detections (in matched arrays) to see");
  app.add_option("--min-plans", min_plans, "plan paths to match");
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    core::InitLogging("coco_rviz_probe");
    Probe pr;
    pr.hsr = coco::ros1_bridge::LoadHsrConfig(hsr_path);
    if (!ros::master::check()) throw std::runtime_error("ROS master unreachable");
    transport::Bus bus(url);
    transport::Loop loop(&bus);
    bus.Subscribe<coco_lcm::world_layout_t>(
        transport::kWorld,
        [&](const coco_lcm::world_layout_t& m) { pr.known = transport::DecodeWorld(m); });
    bus.Subscribe<coco_lcm::belief_t>(transport::kBelief, [&](const coco_lcm::belief_t& m) {
      pr.beliefs.push_back(m);
      if (pr.beliefs.size() > 50) pr.beliefs.pop_front();
    });
    bus.Subscribe<coco_lcm::plan_request_t>(
        transport::kPlanRequest,
        [&](const coco_lcm::plan_request_t& m) { pr.target = m.target_object; });
    bus.Subscribe<coco_lcm::observation_t>(
        transport::kObservation, [&](const coco_lcm::observation_t& m) {
          pr.observations.push_back(transport::DecodeObservation(m));
          if (pr.observations.size() > 20) pr.observations.pop_front();
        });
    bus.Subscribe<coco_lcm::plan_t>(transport::kPlan, [&](const coco_lcm::plan_t& m) {
      core::Plan p = transport::DecodePlan(m);
      if (p.status != core::PlanStatus::kSolved) return;
      pr.plans.push_back(std::move(p));
      if (pr.plans.size() > 20) pr.plans.pop_front();
    });
    ros::NodeHandle nh;
    using MA = MarkerArray::ConstPtr;
    const auto& rc = pr.hsr.rviz;
    auto s1 = nh.subscribe<MarkerArray>(
        rc.belief_topic, 10,
        boost::function<void(const MA&)>([&](const MA& m) { pr.OnBelief(*m); }));
    auto s2 = nh.subscribe<MarkerArray>(
        rc.detections_topic, 10,
        boost::function<void(const MA&)>([&](const MA& m) { pr.OnDetections(*m); }));
    auto s3 = nh.subscribe<nav_msgs::Path>(
        rc.plan_topic, 10,
        boost::function<void(const nav_msgs::Path::ConstPtr&)>(
            [&](const nav_msgs::Path::ConstPtr& m) { pr.OnPath(*m); }));
    auto s4 = nh.subscribe<MarkerArray>(
        rc.plan_markers_topic, 10,
        boost::function<void(const MA&)>([&](const MA& m) { pr.OnPlanMarkers(*m); }));
    auto s5 = nh.subscribe<MarkerArray>(
        rc.world_topic, 10, boost::function<void(const MA&)>([&](const MA& m) { pr.OnWorld(*m); }));
    const double start = core::MonotonicSeconds();
    int rc_exit = 1;
    loop.AddTimer(0.01, [&] {
      ros::spinOnce();
      const bool done = static_cast<int>(pr.belief_seqs.size()) >= min_beliefs &&
                        pr.detections_seen >= min_detections && pr.paths >= min_plans &&
                        pr.world_arrays > 0 && pr.views > 0;
      if (!pr.error.empty()) {
        std::cout << "FAIL: " << pr.error << "\n" << pr.Summary() << std::endl;
        loop.Stop();
      } else if (done) {
        std::cout << "rviz probe OK: " << pr.Summary() << std::endl;
        rc_exit = 0;
        loop.Stop();
      } else if (core::MonotonicSeconds() - start > timeout_s) {
        std::cout << "FAIL: timeout after " << timeout_s << " s: " << pr.Summary() << std::endl;
        loop.Stop();
      }
    });
    loop.Run();
    ros::shutdown();
    return rc_exit;
  } catch (const std::exception& e) {
    std::cerr << "coco_rviz_probe: " << e.what() << std::endl;
    return 2;
  }
}
