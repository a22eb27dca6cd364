# One folder per module: include/coco/<name>/, src/, test/, <name>_node.cpp.
# Keep this list explicit; a module's CMakeLists.txt must configure on its own.
add_subdirectory(core)
add_subdirectory(transport)
foreach(m estimator llm planner executor)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
