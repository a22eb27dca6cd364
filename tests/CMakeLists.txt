# Integration and end-to-end tests that start real processes.
coco_script_test(NAME launch_supervisor
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/launch_test.sh
  LABELS integration TIMEOUT 180)
coco_script_test(NAME lcm_spy
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/lcm_spy_test.sh
  LABELS integration TIMEOUT 180)
