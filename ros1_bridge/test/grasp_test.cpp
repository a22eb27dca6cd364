// The grasp check of a pick (gripper.grasp_check): the hand joint after closing tells a grasp
// from a miss; its config keys and their errors. No ROS master.
#include <gtest/gtest.h>

#include "coco/ros1_bridge/hsr_config.h"
#include "coco/ros1_bridge/ros_codec.h"
#include "hsr_config_error.h"

namespace coco::ros1_bridge {
namespace {

using test::ErrorOf;

TEST(Grasp, HandAtTheClosedLimitHoldsNothing) {
  const GripperConfig g;  // closed -0.1, open 1.2, empty at or below -0.05
  EXPECT_EQ(GraspMissReason(g, -0.1),
            "grasp missed: hand_motor_joint at -0.100 rad after closing (at or below -0.050 rad: "
            "nothing held)");
  EXPECT_NE(GraspMissReason(g, -0.05), "");   // at the threshold: empty
  EXPECT_NE(GraspMissReason(g, -0.3), "");    // beyond the closed command: empty
  EXPECT_EQ(GraspMissReason(g, -0.049), "");  // fingers stopped on something
  EXPECT_EQ(GraspMissReason(g, 0.35), "");
}

TEST(Grasp, AGripperThatClosesUpwardsIsCheckedTheOtherWay) {
  GripperConfig g;
  g.open_position = 0.0;
  g.closed_position = 0.8;
  g.empty_threshold = 0.75;
  g.joint = "gripper_finger";
  EXPECT_EQ(GraspMissReason(g, 0.8),
            "grasp missed: gripper_finger at 0.800 rad after closing (at or above 0.750 rad: "
            "nothing held)");
  EXPECT_EQ(GraspMissReason(g, 0.4), "");
}

TEST(Grasp, ConfigKeysAndTheirErrors) {
  const HsrConfig d;
  EXPECT_TRUE(d.gripper.grasp_check);
  EXPECT_EQ(d.gripper.empty_threshold, -0.05);
  const HsrConfig c = LoadHsrConfig(std::string(COCO_SOURCE_DIR) + "/config/hsr.yaml");
  EXPECT_EQ(c.gripper.grasp_check, d.gripper.grasp_check);
  EXPECT_EQ(c.gripper.empty_threshold, d.gripper.empty_threshold);
  EXPECT_EQ(c.gripper.grasp_check_wait_s, d.gripper.grasp_check_wait_s);
  EXPECT_EQ(ErrorOf("gripper:\n  empty_threshold: 1.5\n"),
            "hsr.yaml:2:3: key 'gripper.empty_threshold': must lie strictly between "
            "gripper.closed_position and gripper.open_position");
  EXPECT_NE(ErrorOf("gripper:\n  empty_threshold: -0.1\n").find("gripper.empty_threshold"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("gripper:\n  grasp_check: false\n  empty_threshold: 1.5\n"), "no error");
  EXPECT_NE(ErrorOf("gripper:\n  grasp_check_wait_s: -1\n").find("gripper.grasp_check_wait_s"),
            std::string::npos);
}

}  // namespace
}  // namespace coco::ros1_bridge
