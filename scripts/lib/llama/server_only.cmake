# Injected into llama.cpp's configure by scripts/setup-llm.sh (CMAKE_PROJECT_INCLUDE): the
# pip package llama-cpp-bin runs `cmake --build .` (every target), but the runtime uses only
# llama-server. At the end of the top-level directory, every target except llama-server
# leaves the default build; what llama-server needs (libllama, ggml, mtmd, ...) is still
# built, as its dependency. Measured in docs/benchmarks.md (issue 27).
include_guard(GLOBAL)
function(_coco_llama_server_only)
  set(dirs ${CMAKE_SOURCE_DIR})
  set(n 0)
  while(dirs)
    list(POP_FRONT dirs d)
    get_property(sub DIRECTORY ${d} PROPERTY SUBDIRECTORIES)
    list(APPEND dirs ${sub})
    get_property(targets DIRECTORY ${d} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t ${targets})
      get_target_property(type ${t} TYPE)
      if(NOT type STREQUAL "INTERFACE_LIBRARY" AND NOT t STREQUAL "llama-server")
        set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL TRUE)
        math(EXPR n "${n} + 1")
      endif()
    endforeach()
  endwhile()
  message(STATUS "coco: ${n} llama.cpp targets left out of the default build (llama-server only)")
endfunction()
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _coco_llama_server_only)
endif()
