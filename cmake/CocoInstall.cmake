# Install and package the runtime (issue 23): `cmake --install build --prefix P` puts the
# libraries, headers, binaries, config, LCM types and launch files under P; another project
# then uses find_package(coco) (cmake/cocoConfig.cmake.in); `cpack -G DEB` in the build
# folder makes a Debian package of the same tree. docs/install.md.
include(CMakePackageConfigHelpers)

# `cmake --build build --target coco_runtime`: every installed binary (the nodes and tools)
# and the lcm-spy jar, without the test executables (scripts/setup.sh builds this; the test
# command builds the rest).
get_property(coco_runtime_targets GLOBAL PROPERTY COCO_RUNTIME_TARGETS)
add_custom_target(coco_runtime DEPENDS ${coco_runtime_targets}
  $<$<TARGET_EXISTS:coco_lcmtypes_jar>:coco_lcmtypes_jar>)

# The derived prior data an install uses instead of the Housekeep annotations (issue 35;
# docs/llm.md "The derived prior data"): made at build time by coco_prior_data from the
# annotations config/coco.yaml names (read-only input beside the repository, never copied
# into it or installed), installed as share/coco/config/priors/prior_data_train.yaml, and the
# installed coco.yaml's llm.prior_data_file points at it. Without the annotations at build
# time there is no file, and the installed gateway's error names llm.prior_data_file.
set(COCO_PRIOR_DATA_CSV ${CMAKE_SOURCE_DIR}/../shared/housekeep/housekeep_rankings.csv)
set(COCO_PRIOR_DATA_FILE ${CMAKE_BINARY_DIR}/priors/prior_data_train.yaml)
if(EXISTS ${COCO_PRIOR_DATA_CSV})
  file(RELATIVE_PATH _rel ${CMAKE_SOURCE_DIR} ${COCO_PRIOR_DATA_FILE})  # a provenance without /home/...
  add_custom_command(OUTPUT ${COCO_PRIOR_DATA_FILE}
    COMMAND coco_prior_data --config config/coco.yaml --out ${_rel} > /dev/null
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    DEPENDS coco_prior_data ${CMAKE_SOURCE_DIR}/config/coco.yaml ${COCO_PRIOR_DATA_CSV}
            ${CMAKE_SOURCE_DIR}/../shared/housekeep/splits.yaml
    COMMENT "Deriving the install's prior data (coco_prior_data)")
  add_custom_target(coco_prior_data_file ALL DEPENDS ${COCO_PRIOR_DATA_FILE})
  add_dependencies(coco_runtime coco_prior_data_file)
  install(FILES ${COCO_PRIOR_DATA_FILE} DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/config/priors)
else()
  message(STATUS "No ${COCO_PRIOR_DATA_CSV}: an install has no derived prior data")
endif()

install(EXPORT coco-targets NAMESPACE coco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coco)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/cocoConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cocoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coco
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cocoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cocoConfig.cmake ${CMAKE_BINARY_DIR}/cocoConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coco)

# Configuration, scenarios, PDDL, launch files; the supervisor and its library.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/config)
# The installed coco.yaml reads the derived prior data, not ../shared/housekeep (above).
# The installed coco.yaml reads the derived prior data, not ../shared/housekeep (above).
install(CODE "set(COCO_INSTALL_DATADIR \"${CMAKE_INSTALL_DATADIR}\")")
install(SCRIPT ${CMAKE_SOURCE_DIR}/cmake/CocoInstalledConfig.cmake)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/coco-launch ${CMAKE_SOURCE_DIR}/scripts/spy.sh
  ${CMAKE_SOURCE_DIR}/scripts/setup-llm.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/scripts)
# The marker that share/coco is an install (scripts/lib/coco_paths.sh, coco-launch): binaries
# in ../../bin, state and the model servers' venv outside the prefix (docs/install.md).
file(WRITE ${CMAKE_BINARY_DIR}/coco-installed
  "# share/coco of an installed CoCo-TAMP ${PROJECT_VERSION}: nothing is written under it\n")
install(FILES ${CMAKE_BINARY_DIR}/coco-installed DESTINATION ${CMAKE_INSTALL_DATADIR}/coco
  RENAME .coco-installed)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scripts/lib/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/scripts/lib USE_SOURCE_PERMISSIONS
  PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/modules/llm/model_servers/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/coco/modules/llm/model_servers USE_SOURCE_PERMISSIONS
  PATTERN "__pycache__" EXCLUDE PATTERN "test_*" EXCLUDE)

# The licence and the third-party notice (every dependency's licence, the offline model's terms
# of use) travel with every install and the .deb: share/doc/coco-tamp (Debian's place).
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/THIRD_PARTY_NOTICES.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/coco-tamp)

# cpack -G DEB (from the build folder): one package with the whole tree; binaries stripped.
set(CPACK_PACKAGE_NAME coco-tamp)
set(CPACK_PACKAGE_VENDOR "CoCo-TAMP runtime")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "CoCo-TAMP: LLM common-sense priors, a hierarchical Bayes filter and a belief-space TAMP planner for a household robot")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /opt/coco)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "CoCo-TAMP maintainers <coco-tamp@localhost>")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime library packages from dpkg-shlibdeps
# What the installed scripts run besides the binaries: coco-launch (python3, PyYAML; ip and
# unshare for --isolated), the model servers' set-up and health checks (python3-venv, pip from
# the registry; curl). Recommended: lcm-spy's (liblcm-java, a JRE) and the compiler that
# share/coco/scripts/setup-llm.sh needs to build llama-server from its PyPI package on board
# (cmake, g++, make; not needed where the model runs on another computer).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-yaml, python3-venv, python3-pip, iproute2, util-linux, curl")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-java, default-jre-headless, cmake, g++, make")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_GENERATOR DEB)
include(CPack)
