# A project outside the runtime's tree that builds against an installed runtime:
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.22)
project(coco_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(coco 0.1 REQUIRED)
add_executable(coco_consumer main.cpp)
target_link_libraries(coco_consumer PRIVATE coco::coco_estimator coco::coco_transport
                      coco::coco_planner)
target_compile_definitions(coco_consumer PRIVATE COCO_DATA_DIR="${coco_DATA_DIR}")
