# coco_visibility: frustum + Bullet ray-cast visibility (core::VisibilityModel). The deployed
# estimator and planner use it, and so does the simulator (sim/ reads it from here).
coco_library(NAME coco_visibility
  SOURCES src/bullet_visibility.cpp
  DEPS coco_core coco::bullet)

coco_gtest(NAME visibility_test
  SOURCES test/bullet_visibility_test.cpp
  DEPS coco_visibility)
