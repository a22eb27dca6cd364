// Start-up of a ROS node that needs the master: wait for it, logging once, and let
// SIGINT/SIGTERM end the wait (the transport loop's own handler is not set yet).
#pragma once

namespace coco::ros1_bridge {

/// Returns true once ros::master::check() answers, false if a signal asked to stop first.
bool WaitForRosMaster();

}  // namespace coco::ros1_bridge
