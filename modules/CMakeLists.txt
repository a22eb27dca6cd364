# One folder per module: include/coco/<name>/, src/, test/, <name>_node.cpp.
# Keep this list explicit; a module's CMakeLists.txt must configure on its own.
# -DCOCO_SKIP="planner;executor" leaves modules out (for working on one module at a time).
# housekeep (the Housekeep annotation reader) comes first: llm's coco_prior_eval and sim's
# generator link it (sim/ needs it; llm builds without coco_prior_eval when it is skipped).
set(COCO_SKIP "" CACHE STRING "Modules to leave out of this build tree")
# visibility (Bullet ray casts) and render (OpenCV top-down pictures) come before the modules
# that use them: the estimator and planner nodes, coco_run_task.
add_subdirectory(core)
add_subdirectory(transport)
add_subdirectory(visibility)
add_subdirectory(render)
foreach(m housekeep estimator llm planner executor)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt AND NOT m IN_LIST COCO_SKIP)
    add_subdirectory(${m})
  endif()
endforeach()
