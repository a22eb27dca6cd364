# coco_rviz (issue: RViz): the belief, the target's particles, the detections and the current
# plan as RViz topics (docs/hsr.md, "RViz"; config/rviz/coco.rviz shows them).
#
#   coco_rviz_markers  the logic (rviz_markers.h): layout / belief / observation / plan ->
#                      visualization_msgs::MarkerArray and nav_msgs::Path; no master
#   coco_rviz          the node: LCM (coco_transport) in, latched ROS topics out
#   coco_rviz_probe    test tool: subscribes the topics and the LCM channels they come from and
#                      checks frames, counts, and that the most believed surface has the tallest bar
#
# ROS dependencies: visualization_msgs, nav_msgs (with the others in ../CMakeLists.txt). The
# runtime's libraries come through coco_ros1_codec (coco_core, the ROS headers); the transport
# is coco::coco_transport in both builds (an ALIAS in the tree, find_package(coco) in catkin).
set(COCO_RVIZ_TRANSPORT coco::coco_transport)

coco_library(NAME coco_rviz_markers
  SOURCES src/rviz_markers.cpp src/rviz_view.cpp
  DEPS coco_ros1_codec spdlog::spdlog)

coco_executable(NAME coco_rviz
  SOURCES coco_rviz_node.cpp
  DEPS coco_rviz_markers ${COCO_RVIZ_TRANSPORT} CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_rviz_probe
  SOURCES test/rviz_probe.cpp
  DEPS coco_rviz_markers ${COCO_RVIZ_TRANSPORT} CLI11::CLI11 spdlog::spdlog)

coco_gtest(NAME rviz_markers_test
  SOURCES test/rviz_markers_test.cpp
  DEPS coco_rviz_markers
  LABELS unit)

# roscore + fake HSR + the whole stack + coco_rviz in a private network namespace; the probe
# checks the topics mid-task against the LCM belief, observations and plans.
if(TARGET coco_fake_hsr)
  coco_script_test(NAME hsr_rviz
    COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/hsr_rviz_test.sh
    LABELS ros TIMEOUT 300)
endif()
