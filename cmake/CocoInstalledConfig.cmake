# Run by `cmake --install` and cpack (cmake/CocoInstall.cmake): the installed
# share/coco/config/coco.yaml names the derived prior data (llm.prior_data_file), which an
# install ships instead of the Housekeep annotations (docs/install.md). Without the file the
# gateway's error names the key and the path.
set(_f "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${COCO_INSTALL_DATADIR}/coco/config/coco.yaml")
file(READ "${_f}" _text)
set(_from "prior_data_file: \"\" ")
set(_to "prior_data_file: config/priors/prior_data_train.yaml ")
string(FIND "${_text}" "${_from}" _at)
if(_at LESS 0)
  message(FATAL_ERROR "${_f}: no `${_from}` line under llm: to point at the derived prior data")
endif()
string(REPLACE "${_from}" "${_to}" _text "${_text}")
file(WRITE "${_f}" "${_text}")
message(STATUS "Installed config: llm.prior_data_file: config/priors/prior_data_train.yaml")
