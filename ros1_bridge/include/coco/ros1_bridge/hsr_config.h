// Every ROS name, frame and timing the bridge (and the fake HSR) uses, read from
// config/hsr.yaml. Defaults are the Toyota HSR's stock ROS 1 interfaces. No ROS here.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "coco/core/config.h"

namespace coco::ros1_bridge {

/// Frames and the robot pose source.
struct FramesConfig {
  std::string map = "map";              ///< frame of everything published on LCM
  std::string base = "base_footprint";  ///< robot base frame (pose_source tf)
  /// "global_pose": geometry_msgs/PoseStamped on pose_topic (HSR localisation output);
  /// "tf": lookup map -> base on every state tick.
  std::string pose_source = "global_pose";
  std::string pose_topic = "/global_pose";
  std::string joint_states_topic = "/hsrb/joint_states";
  void Read(core::ConfigReader& r);
};

/// Base navigation through move_base's actionlib interface.
struct NavigationConfig {
  std::string action = "/move_base/move";  ///< move_base_msgs/MoveBaseAction server
  /// false: one goal = the path's final waypoint (move_base plans its own path);
  /// true: every waypoint after the start is sent as a goal in turn.
  bool send_intermediate_waypoints = false;
  double timeout_s = 120.0;    ///< default when the command's timeout_s is 0 [s]
  double server_wait_s = 5.0;  ///< reject move_base if the server is not connected by then [s]
  void Read(core::ConfigReader& r);
};

/// Head pan/tilt through a JointTrajectory command topic.
struct HeadConfig {
  std::string topic = "/hsrb/head_trajectory_controller/command";
  std::string pan_joint = "head_pan_joint";
  std::string tilt_joint = "head_tilt_joint";
  double move_time_s = 1.0;     ///< time_from_start of the single trajectory point [s]
  double tolerance_rad = 0.05;  ///< |joint - target| counted as reached [rad]
  /// "joint_states": succeed when both joints are within tolerance (fail at timeout_s);
  /// "time": succeed after move_time_s + settle_s regardless of joint states.
  std::string done_when = "joint_states";
  double settle_s = 0.2;   ///< extra wait after reaching the target [s]
  double timeout_s = 5.0;  ///< default head timeout [s]
  /// The torso lift that raises the head: a joint of arm.joints, commanded through the arm
  /// trajectory controller. Camera height = camera.min_height_m + height_per_lift * lift
  /// (the HSR's torso_lift_joint mimics arm_lift_joint with factor 0.5).
  std::string lift_joint = "arm_lift_joint";
  double height_per_lift = 0.5;    ///< camera height change per metre of lift joint [m/m]
  double lift_tolerance_m = 0.01;  ///< |camera height - target| counted as reached [m]
  void Read(core::ConfigReader& r);
};

/// Arm joints through a JointTrajectory command topic, with fixed poses for pick/place.
struct ArmConfig {
  std::string topic = "/hsrb/arm_trajectory_controller/command";
  std::vector<std::string> joints = {"arm_lift_joint", "arm_flex_joint", "arm_roll_joint",
                                     "wrist_flex_joint", "wrist_roll_joint"};
  /// Joint positions (order of `joints`) [m for arm_lift, rad otherwise].
  std::vector<double> carry_pose = {0.0, 0.0, -1.57, -1.57, 0.0};  ///< HSR "go" pose
  std::vector<double> pick_pose = {0.25, -1.57, 0.0, 0.0, 0.0};    ///< arm forward, table height
  std::vector<double> place_pose = {0.25, -1.57, 0.0, 0.0, 0.0};
  double move_time_s = 3.0;  ///< time_from_start of each arm motion [s]
  void Read(core::ConfigReader& r);
};

/// Gripper through a JointTrajectory command topic.
struct GripperConfig {
  std::string topic = "/hsrb/gripper_controller/command";
  std::string joint = "hand_motor_joint";
  double open_position = 1.2;     ///< hand_motor_joint open [rad]
  double closed_position = -0.1;  ///< hand_motor_joint closed [rad]
  double move_time_s = 1.0;       ///< [s]
  /// Pick: after the close step, read `joint` from joint_states. A hand closed on nothing
  /// reaches its closed limit, so a position at or beyond empty_threshold (on the closed side,
  /// i.e. <= it when closed_position < open_position) means nothing is held: the pick FAILS
  /// with the measured position (after the arm is back in the carry pose).
  bool grasp_check = true;
  double empty_threshold = -0.05;  ///< strictly between closed_position and open_position [rad]
  /// Wait this long after the close step for a joint_states message carrying `joint` [s].
  double grasp_check_wait_s = 1.0;
  void Read(core::ConfigReader& r);
};

/// The perception adapter's topic (coco_ros_msgs/DetectionArray) and the detect window.
struct PerceptionConfig {
  std::string topic = "/coco/detections";
  double dwell_s = 1.0;          ///< detect: collect this long after the head settles [s]
  double min_confidence = 0.3;   ///< drop weaker detections [0,1]
  double merge_radius_m = 0.15;  ///< same-class detections closer than this are one object [m]
  double tf_wait_s = 0.3;        ///< wait this long for tf at a detection's stamp [s]
  /// After tf_wait_s: use the latest transform (true) or drop the detection array (false).
  bool tf_fallback_latest = true;
  /// Surface labelling: a detection belongs to a surface whose footprint (grown by this) contains
  /// it and whose top is at most surface_above_m below it [m].
  double surface_margin_m = 0.1;
  double surface_above_m = 0.4;
  /// Head aim for detect: "command" uses the command's head pan/tilt, "target" aims the camera
  /// at the command's target point from the current base pose (core::AimHead).
  std::string aim = "command";
  void Read(core::ConfigReader& r);
};

/// The bridge process itself.
struct BridgeConfig {
  std::string layout_file = "config/scenarios/hsr_apartment.yaml";  ///< known layout (COCO_WORLD)
  double spin_period_s = 0.01;       ///< ros::spinOnce period [s] (100 Hz)
  double state_period_s = 0.1;       ///< COCO_ROBOT_STATE period [s]
  double world_period_s = 1.0;       ///< COCO_WORLD period [s]
  double master_retry_s = 2.0;       ///< ROS master check period while unreachable [s]
  double pick_place_settle_s = 0.5;  ///< wait after each arm/gripper step beyond its move time [s]
  /// A head/arm/gripper command waits this long for the topic's first subscriber (the
  /// controller), then the action is rejected (failed if part of it already ran) [s].
  double subscriber_wait_s = 5.0;
  void Read(core::ConfigReader& r);
};

/// coco_boxes_to_detections: 2-D detector boxes (darknet_ros) + the registered depth image ->
/// coco_ros_msgs/DetectionArray in frames.map on perception.topic (docs/hsr.md).
struct BoxesConfig {
  std::string boxes_topic = "/darknet_ros/bounding_boxes";  ///< darknet_ros_msgs/BoundingBoxes
  /// darknet_ros_msgs/ObjectCount. darknet_ros sends no BoundingBoxes for a frame without
  /// detections, only a count of 0: that publishes an empty array. "" = not subscribed.
  std::string object_count_topic = "/darknet_ros/found_object";
  /// Depth registered to the RGB camera the detector sees (same pixel grid as the boxes).
  std::string depth_topic = "/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw";
  std::string camera_info_topic = "/hsrb/head_rgbd_sensor/depth_registered/camera_info";
  /// Largest stamp difference paired: boxes' image_header <-> depth, depth <-> camera_info [s].
  double sync_slop_s = 0.05;
  double frame_buffer_s = 1.0;   ///< depth frames kept for boxes that arrive late [s]
  double box_wait_s = 0.5;       ///< boxes newer than every depth frame wait this long [s]
  double center_fraction = 0.5;  ///< depth = median over this central part, per axis (0,1]
  /// A box whose central part has fewer valid depth pixels than this fraction is dropped [0,1].
  double min_valid_fraction = 0.1;
  double min_depth_m = 0.2;  ///< valid depth readings lie in [min_depth_m, max_depth_m] [m]
  double max_depth_m = 6.0;
  double tf_wait_s = 0.2;        ///< wait this long for map <- camera at the image stamp [s]
  double stats_period_s = 30.0;  ///< period of the counts line (drops, unknown classes) [s]
  double log_throttle_s = 5.0;   ///< the same warning at most once per this [s]
  /// Detector class -> Housekeep class (the layout's object_classes). Other classes are counted
  /// and dropped. A `classes` map in the file replaces this whole table.
  std::map<std::string, std::string> classes = {{"apple", "apple"},
                                                {"backpack", "backpack"},
                                                {"banana", "banana"},
                                                {"book", "book"},
                                                {"bottle", "water_bottle"},
                                                {"bowl", "bowl"},
                                                {"cereal_box", "cereal_box"},
                                                {"clock", "clock"},
                                                {"cracker_box", "cracker_box"},
                                                {"cup", "cup"},
                                                {"fork", "fork"},
                                                {"hair drier", "hair_dryer"},
                                                {"handbag", "handbag"},
                                                {"keyboard", "keyboard"},
                                                {"knife", "knife"},
                                                {"laptop", "laptop"},
                                                {"mouse", "mouse"},
                                                {"orange", "orange"},
                                                {"potted plant", "plant"},
                                                {"remote", "remote_control"},
                                                {"scissors", "scissors"},
                                                {"screwdriver", "screwdriver"},
                                                {"spoon", "spoon"},
                                                {"teddy bear", "stuffed_toy"},
                                                {"toaster", "toaster"},
                                                {"umbrella", "umbrella"},
                                                {"vase", "vase"}};
  void Read(core::ConfigReader& r);
};

/// coco_rviz: the belief, the target's particles, the last detections and the current plan as
/// RViz topics (docs/hsr.md, "RViz"). Every marker is in frames.map. All topics are latched;
/// a topic is republished when its input changed, at most once per period_s.
struct RvizConfig {
  /// visualization_msgs/MarkerArray: per surface a bar (height and colour by bel(x_r, x_s)) and
  /// a text label with the percentage; the target's particles (POINTS); where it was found.
  std::string belief_topic = "/coco/rviz/belief";
  /// MarkerArray: the last observation's detections (sphere + class label each).
  std::string detections_topic = "/coco/rviz/detections";
  /// nav_msgs/Path: the move_base waypoints of the current plan, in order.
  std::string plan_topic = "/coco/rviz/plan";
  /// MarkerArray: the next detect's view (camera frustum, line of sight, label) and the robot.
  std::string plan_markers_topic = "/coco/rviz/plan_markers";
  /// MarkerArray: the known layout (room outlines and names, surfaces, walls, obstacles).
  std::string world_topic = "/coco/rviz/world";
  /// MarkerArray: the household memory's remembered objects (a sphere each, as opaque as the
  /// robot is sure it is still there, and a "<class> <percent>" label).
  std::string memory_topic = "/coco/rviz/memory";
  double period_s = 0.5;        ///< a changed topic is republished at most this often [s]
  double world_period_s = 5.0;  ///< the layout at most this often (it rarely changes) [s]
  /// Object whose belief is drawn; "" = the target of the executor's plan requests, else the
  /// belief's first object.
  std::string object;
  double bar_max_height_m = 0.6;   ///< bar height at probability 1 (plus bar_min_height_m) [m]
  double bar_min_height_m = 0.01;  ///< so that a zero-probability bar stays visible [m]
  double bar_diameter_m = 0.2;     ///< [m]
  double text_height_m = 0.18;     ///< height of an upper-case letter of the labels [m]
  double particle_size_m = 0.03;   ///< [m]
  double detection_size_m = 0.1;   ///< [m]
  double view_range_m = 1.5;  ///< depth of the drawn camera frustums; 0 = camera.max_range_m [m]
  void Read(core::ConfigReader& r);
};

struct HsrConfig {
  std::string source;  ///< file it was read from ("" for defaults)
  FramesConfig frames;
  NavigationConfig navigation;
  HeadConfig head;
  ArmConfig arm;
  GripperConfig gripper;
  PerceptionConfig perception;
  BridgeConfig bridge;
  BoxesConfig boxes;
  RvizConfig rviz;
  void Read(core::ConfigReader& r);
};

/// Reads config/hsr.yaml (every section optional, unknown keys are errors naming
/// file:line:col and the key). Throws core::ConfigError.
HsrConfig LoadHsrConfig(const std::string& path);
HsrConfig ParseHsrConfig(const std::string& text, const std::string& source_name);

}  // namespace coco::ros1_bridge
