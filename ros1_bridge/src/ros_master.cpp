#include "coco/ros1_bridge/ros_master.h"

#include <ros/ros.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

namespace coco::ros1_bridge {
namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

bool WaitForRosMaster() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  bool said = false;
  while (!g_stop && !ros::master::check()) {
    if (!said) spdlog::warn("waiting for the ROS master at {}", ros::master::getURI());
    said = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  return !g_stop;
}

}  // namespace coco::ros1_bridge
