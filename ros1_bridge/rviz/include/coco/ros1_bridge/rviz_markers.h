// What coco_rviz shows in RViz: pure functions from the LCM side's core types (layout, belief,
// observation, plan, robot state) to visualization_msgs / nav_msgs messages. No node handle, no
// master: unit-tested without roscore (test/rviz_markers_test.cpp).
//
// Every marker is in `frame` (frames.map). Each MarkerArray starts with one DELETEALL marker,
// so markers of the previous array that are not sent again (fewer detections, a found object
// forgotten) disappear in RViz. Namespaces and ids:
//
//   belief      "bars" id s, "labels" id s (one per surface s of the layout), "particles" id 0
//               (POINTS, every particle of the object's belief summary), "found" id 0 (SPHERE)
//   detections  "detections" id i (SPHERE), "detection_labels" id i (TEXT), per detection i;
//               "look" id 0 (LINE_LIST: the camera frustum at capture)
//   plan        "view" id 0 (LINE_LIST: the next detect's camera frustum), id 1 (ARROW: the line
//               of sight to the detect's target), "view_label" id 0; "robot" id 0 (CYLINDER),
//               id 1 (ARROW: heading)
//   memory      "remembered" id i (SPHERE, alpha 0.15 + 0.85 p_there), "remembered_labels" id i
//   world       "rooms" id r (LINE_STRIP outline), "room_names" id r, "surfaces" id s (CUBE),
//               "walls" id i, "obstacles" id i (CUBE)
#pragma once

#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"

namespace coco::ros1_bridge {

/// Colour ramp for a probability: blue (0) -> cyan -> green -> yellow -> red (1), on sqrt(p)
/// so that the spread-out probabilities of a prior are told apart. Alpha 1.
std_msgs::ColorRGBA ProbabilityColor(double p);

/// "42%" (>= 10%), "4.2%" (< 10%), as in the labels.
std::string PercentText(double p);

/// Height of a surface's bar: bar_min_height_m + bar_max_height_m * p [m].
double BarHeight(const RvizConfig& cfg, double p);

/// Index of the surface with the largest bel(x_r, x_s) (the first of equals), -1 if none.
int MostBelievedSurface(const core::Household& known, const core::ObjectBelief& b);

/// The object drawn: `preferred` if the belief has it, else the belief's first object, else
/// null.
const core::ObjectBelief* ObjectToShow(const core::BeliefState& belief,
                                       const std::string& preferred);

/// One bar + one label per surface of `known` (bar on the surface's top face, height
/// BarHeight(bel(x_r, x_s)), colour ProbabilityColor; label "<surface>\n<percent>" above it),
/// the particles of `b` as one POINTS marker (colour by bel(x_r, x_s) x weight, relative to the
/// heaviest), and a sphere where it was found.
visualization_msgs::MarkerArray BeliefMarkers(const core::Household& known,
                                              const core::ObjectBelief& b, const RvizConfig& cfg,
                                              const std::string& frame, const ros::Time& stamp);

/// A sphere and a "<class> <confidence>" label per detection of `o` (the target's class green,
/// others orange) and the camera frustum at capture (grey).
visualization_msgs::MarkerArray DetectionMarkers(const core::Observation& o,
                                                 const std::string& target,
                                                 const core::CameraConfig& cam,
                                                 const RvizConfig& cfg, const std::string& frame,
                                                 const ros::Time& stamp);

/// The 8 edges of a camera frustum of depth `range_m` (16 points, pairs: apex to each far
/// corner, then the far rectangle).
std::vector<geometry_msgs::Point> FrustumLines(const core::CameraPose& pose,
                                               const core::CameraConfig& cam, double range_m);

/// Every waypoint of the plan's move_base actions in order (a waypoint equal to the previous
/// one is not repeated), orientation = waypoint yaw.
nav_msgs::Path PlanPath(const core::Plan& plan, const std::string& frame, const ros::Time& stamp);

/// Where the plan's first detect will look from: the base at the end of the move_base actions
/// before it (else `robot`'s base), its head pan/tilt, its camera height (<= 0: `robot`'s).
/// nullopt if the plan has no detect, or it needs `robot` and there is none.
std::optional<core::CameraPose> NextDetectView(const core::Plan& plan,
                                               const std::optional<core::RobotState>& robot,
                                               const core::CameraConfig& cam);

/// The next detect's view (frustum to view_range_m or camera.max_range_m, line of sight to its
/// target, "next: detect <object> on <surface> (<percent>)") and the robot (if known).
visualization_msgs::MarkerArray PlanMarkers(const core::Plan& plan,
                                            const std::optional<core::RobotState>& robot,
                                            const core::CameraConfig& cam, const RvizConfig& cfg,
                                            const std::string& frame, const ros::Time& stamp);

/// The household memory: a sphere per remembered object where it was last seen (magenta, alpha
/// 0.15 + 0.85 p_there) and a "<class> <percent>" label.
visualization_msgs::MarkerArray MemoryMarkers(const core::MemorySummary& m, const RvizConfig& cfg,
                                              const std::string& frame, const ros::Time& stamp);

/// The known layout: room outlines with names, surfaces, walls, obstacles.
visualization_msgs::MarkerArray WorldMarkers(const core::Household& known, const RvizConfig& cfg,
                                             const std::string& frame, const ros::Time& stamp);

}  // namespace coco::ros1_bridge
