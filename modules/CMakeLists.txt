# One folder per module: include/coco/<name>/, src/, test/, <name>_node.cpp.
# Keep this list explicit; a module's CMakeLists.txt must configure on its own.
# -DCOCO_SKIP="planner;executor" leaves modules out (for working on one module at a time).
set(COCO_SKIP "" CACHE STRING "Modules to leave out of this build tree")
add_subdirectory(core)
add_subdirectory(transport)
foreach(m estimator llm planner executor)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt AND NOT m IN_LIST COCO_SKIP)
    add_subdirectory(${m})
  endif()
endforeach()
