# coco_transport: the only library that links LCM. Nodes use it; logic libraries do not.
coco_library(NAME coco_transport
  SOURCES src/bus.cpp src/codec.cpp src/codec_planning.cpp src/codec_services.cpp src/action_server.cpp
  DEPS coco_lcmtypes coco_core PkgConfig::LCM spdlog::spdlog)

coco_gtest(NAME transport_test
  SOURCES test/bus_test.cpp test/lcmtypes_test.cpp test/codec_test.cpp
  DEPS coco_transport)

# The robot side of the action protocol (coco_sim and coco_ros1_bridge) over memq://.
coco_gtest(NAME action_server_test
  SOURCES test/action_server_test.cpp
  DEPS coco_transport
  LABELS unit)

# Small tools: publish/receive a project type (used by the supervisor integration test and
# handy for checking a network namespace by hand).
coco_executable(NAME coco_ping SOURCES tools/coco_ping.cpp DEPS coco_transport CLI11::CLI11)
coco_executable(NAME coco_garbage SOURCES tools/coco_garbage.cpp DEPS coco_transport CLI11::CLI11)
# A misbehaving publisher for load tests (scripts/soak.sh --flood): one channel, bounded in time.
coco_executable(NAME coco_flood SOURCES tools/coco_flood.cpp DEPS coco_transport CLI11::CLI11)
# A userspace netem for the chaos soak (scripts/soak.sh --chaos): delay, jitter, duplication
# and reordering on an NFQUEUE (this kernel has no netem qdisc). Needs libnetfilter-queue-dev
# (scripts/apt-packages.txt); without it the chaos soak says what to install.
add_library(coco_netem_schedule STATIC tools/netem_schedule.cpp)
target_include_directories(coco_netem_schedule PUBLIC tools)
coco_warnings(coco_netem_schedule)
coco_gtest(NAME netem_schedule_test
  SOURCES test/netem_schedule_test.cpp
  DEPS coco_netem_schedule
  LABELS unit)
pkg_check_modules(NFQ IMPORTED_TARGET libnetfilter_queue)
if(NFQ_FOUND)
  coco_executable(NAME coco_netem SOURCES tools/coco_netem.cpp
    DEPS coco_netem_schedule coco_core PkgConfig::NFQ CLI11::CLI11)
else()
  message(STATUS "libnetfilter_queue not found: coco_netem (the chaos soak's netem) not built; "
                 "apt-get install libnetfilter-queue-dev")
endif()
