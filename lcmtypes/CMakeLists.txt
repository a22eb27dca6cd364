# LCM message types (package coco_lcm): C++ headers for the nodes, a jar for lcm-spy.
set(COCO_LCM_FILES
  box_t.lcm
  room_t.lcm
  surface_t.lcm
  world_layout_t.lcm
  robot_state_t.lcm
  action_command_t.lcm
  action_status_t.lcm
  camera_t.lcm
  detection_t.lcm
  observation_t.lcm
  particle_t.lcm
  object_belief_t.lcm
  belief_t.lcm
  plan_request_t.lcm
  plan_t.lcm
  llm_request_t.lcm
  llm_reply_t.lcm
  detect_record_t.lcm
  episode_report_t.lcm
  task_t.lcm
  heartbeat_t.lcm
  sim_scenario_t.lcm
  remembered_object_t.lcm
  memory_t.lcm
  memory_command_t.lcm
)
set(GEN_DIR ${CMAKE_BINARY_DIR}/lcmtypes)
set(CPP_OUT ${GEN_DIR}/include)
set(JAVA_OUT ${GEN_DIR}/java)
set(LCM_ABS)
set(HPP_OUT)
set(JAVA_SRC)
foreach(f ${COCO_LCM_FILES})
  get_filename_component(stem ${f} NAME_WE)
  list(APPEND LCM_ABS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND HPP_OUT ${CPP_OUT}/coco_lcm/${stem}.hpp)
  list(APPEND JAVA_SRC ${JAVA_OUT}/coco_lcm/${stem}.java)
endforeach()

add_custom_command(
  OUTPUT ${HPP_OUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CPP_OUT}
  COMMAND ${LCM_GEN} -x --cpp-std c++11 --cpp-hpath ${CPP_OUT} ${LCM_ABS}
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/harden_decode.sh ${HPP_OUT}
  DEPENDS ${LCM_ABS} ${CMAKE_CURRENT_SOURCE_DIR}/harden_decode.sh
  COMMENT "lcm-gen C++ (coco_lcm)")
add_custom_target(coco_lcmtypes_gen DEPENDS ${HPP_OUT})

add_library(coco_lcmtypes INTERFACE)
add_dependencies(coco_lcmtypes coco_lcmtypes_gen)
target_include_directories(coco_lcmtypes SYSTEM INTERFACE $<BUILD_INTERFACE:${CPP_OUT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(coco_lcmtypes INTERFACE PkgConfig::LCM)
install(TARGETS coco_lcmtypes EXPORT coco-targets)
install(DIRECTORY ${CPP_OUT}/coco_lcm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${LCM_ABS} DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/lcmtypes)

# Java jar for lcm-spy (scripts/spy.sh): lcm-gen -j, javac against lcm.jar, jar.
set(LCM_JAR /usr/share/java/lcm.jar)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND EXISTS ${LCM_JAR})
  set(JAR ${GEN_DIR}/coco_lcmtypes.jar)
  add_custom_command(
    OUTPUT ${JAR}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${JAVA_OUT}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${JAVA_OUT}/classes
    COMMAND ${LCM_GEN} -j --jpath ${JAVA_OUT} ${LCM_ABS}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${JAVA_OUT}/classes ${JAVA_SRC}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${JAR} -C ${JAVA_OUT}/classes .
    DEPENDS ${LCM_ABS}
    COMMENT "lcm-gen Java + jar for lcm-spy")
  add_custom_target(coco_lcmtypes_jar ALL DEPENDS ${JAR})
  install(FILES ${JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/java)
else()
  message(WARNING "javac/jar or ${LCM_JAR} missing: no lcm-spy types jar")
endif()
