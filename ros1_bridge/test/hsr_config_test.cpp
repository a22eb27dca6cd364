// config/hsr.yaml loader: defaults, the repository file, and errors that name file:line:col
// and the key.
#include "coco/ros1_bridge/hsr_config.h"
#include "hsr_config_error.h"

#include <gtest/gtest.h>

namespace coco::ros1_bridge {
namespace {

using test::ErrorOf;

TEST(HsrConfig, EmptyFileGivesTheStockHsrNames) {
  const HsrConfig c = ParseHsrConfig("{}", "hsr.yaml");
  EXPECT_EQ(c.navigation.action, "/move_base/move");
  EXPECT_EQ(c.head.topic, "/hsrb/head_trajectory_controller/command");
  EXPECT_EQ(c.arm.joints.size(), 5u);
  EXPECT_EQ(c.frames.pose_topic, "/global_pose");
  EXPECT_EQ(c.frames.joint_states_topic, "/hsrb/joint_states");
}

TEST(HsrConfig, RepositoryFileMatchesTheDefaults) {
  const HsrConfig c = LoadHsrConfig(std::string(COCO_SOURCE_DIR) + "/config/hsr.yaml");
  const HsrConfig d;
  EXPECT_EQ(c.frames.map, d.frames.map);
  EXPECT_EQ(c.frames.base, d.frames.base);
  EXPECT_EQ(c.frames.pose_source, d.frames.pose_source);
  EXPECT_EQ(c.navigation.action, d.navigation.action);
  EXPECT_EQ(c.navigation.timeout_s, d.navigation.timeout_s);
  EXPECT_EQ(c.head.topic, d.head.topic);
  EXPECT_EQ(c.head.tolerance_rad, d.head.tolerance_rad);
  EXPECT_EQ(c.head.lift_joint, d.head.lift_joint);
  EXPECT_EQ(c.head.height_per_lift, d.head.height_per_lift);
  EXPECT_EQ(c.head.lift_tolerance_m, d.head.lift_tolerance_m);
  EXPECT_EQ(c.arm.joints, d.arm.joints);
  EXPECT_EQ(c.arm.pick_pose, d.arm.pick_pose);
  EXPECT_EQ(c.arm.carry_pose, d.arm.carry_pose);
  EXPECT_EQ(c.gripper.topic, d.gripper.topic);
  EXPECT_EQ(c.gripper.open_position, d.gripper.open_position);
  EXPECT_EQ(c.perception.topic, d.perception.topic);
  EXPECT_EQ(c.perception.dwell_s, d.perception.dwell_s);
  EXPECT_EQ(c.bridge.layout_file, d.bridge.layout_file);
  EXPECT_EQ(c.bridge.spin_period_s, d.bridge.spin_period_s);
  EXPECT_EQ(c.bridge.subscriber_wait_s, d.bridge.subscriber_wait_s);
}

TEST(HsrConfig, UnknownKeyNamesFileLineColumnAndKey) {
  EXPECT_EQ(ErrorOf("head:\n  move_time_s: 1.0\n  tpoic: /x\n"),
            "hsr.yaml:3:3: key 'head.tpoic': unknown key (did you mean 'topic'?)");
}

TEST(HsrConfig, BadValuesNameTheKey) {
  EXPECT_EQ(ErrorOf("frames:\n  pose_source: odom\n"),
            "hsr.yaml:2:3: key 'frames.pose_source': expected one of global_pose, tf, "
            "got \"odom\"");
  EXPECT_NE(ErrorOf("arm:\n  pick_pose: [0.1, 0.2]\n").find("key 'arm.pick_pose'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("arm:\n  joints: [a, b]\n").find("arm.carry_pose"), std::string::npos);
  EXPECT_NE(ErrorOf("head:\n  topic: \"\"\n").find("key 'head.topic': must not be empty"),
            std::string::npos);
  EXPECT_NE(ErrorOf("perception:\n  min_confidence: 1.5\n").find("perception.min_confidence"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("head:\n  lift_joint: torso_lift_joint\n"),
            "hsr.yaml: key 'head.lift_joint': 'torso_lift_joint' must be one of arm.joints (it "
            "is commanded through the arm controller)");
  EXPECT_NE(ErrorOf("head:\n  height_per_lift: 0\n").find("key 'head.height_per_lift'"),
            std::string::npos);
}

}  // namespace
}  // namespace coco::ros1_bridge
