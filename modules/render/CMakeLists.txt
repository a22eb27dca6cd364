coco_library(NAME coco_render
  SOURCES src/render.cpp
  DEPS coco_core ${OpenCV_LIBS})
target_include_directories(coco_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

coco_executable(NAME coco_render_tool SOURCES coco_render.cpp
  DEPS coco_render CLI11::CLI11 spdlog::spdlog)
set_target_properties(coco_render_tool PROPERTIES OUTPUT_NAME coco_render)

coco_gtest(NAME render_test
  SOURCES test/render_test.cpp
  DEPS coco_render)
