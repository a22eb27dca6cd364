# coco_llm: OpenAI-compatible HTTP client (libcurl), the paper's prompts and scoring, an SQLite
# response cache. No LCM here; the node adds the transport. The Housekeep prior evaluation
# (coco_prior_eval) reads the annotations through coco_housekeep (modules/housekeep).
coco_library(NAME coco_llm
  SOURCES
    src/config.cpp
    src/http_client.cpp
    src/cache.cpp
    src/openai.cpp
    src/prompts.cpp
    src/scoring.cpp
    src/gateway.cpp
    src/gateway_detail.cpp
    src/gateway_priors.cpp
    src/gateway_semantics.cpp
    src/prior_data.cpp
    src/calibration.cpp
  DEPS coco_core coco_housekeep CURL::libcurl nlohmann_json::nlohmann_json SQLite::SQLite3 Threads::Threads
  PRIVATE_DEPS spdlog::spdlog)

# The LCM side of the node, a library so the node test can drive it over memq://.
coco_library(NAME coco_llm_node
  SOURCES lcm/request_server.cpp
  DEPS coco_llm coco_transport coco_lcmtypes
  PRIVATE_DEPS spdlog::spdlog)
target_include_directories(coco_llm_node PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/coco/llm>)
install(FILES lcm/request_server.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coco/llm/lcm)

coco_executable(NAME coco_llm_gateway
  SOURCES llm_gateway_node.cpp
  DEPS coco_llm_node CLI11::CLI11 spdlog::spdlog)

# Needs modules/housekeep; left out when housekeep is in COCO_SKIP.
if(TARGET coco_housekeep)
  coco_executable(NAME coco_prior_eval
    SOURCES tools/prior_eval.cpp
    DEPS coco_llm coco_housekeep CLI11::CLI11 spdlog::spdlog)
endif()

coco_executable(NAME coco_llm_cache
  SOURCES tools/llm_cache.cpp
  DEPS coco_llm CLI11::CLI11)

# The derived prior data a deployment ships instead of the annotations (llm.prior_data_file).
coco_executable(NAME coco_prior_data
  SOURCES tools/prior_data.cpp
  DEPS coco_llm CLI11::CLI11 spdlog::spdlog)

# Unit: pure functions, the cache, and the client against a scripted HTTP server in-process.
coco_gtest(NAME llm_unit_test
  SOURCES test/prompts_test.cpp test/parse_test.cpp test/scoring_test.cpp test/cache_test.cpp
          test/config_test.cpp test/prior_data_test.cpp test/prior_data_file_test.cpp
          test/calibration_test.cpp
  DEPS coco_llm
  LABELS unit)

# Integration: the gateway against a misbehaving HTTP server on 127.0.0.1 run by the test.
coco_gtest(NAME llm_failure_test
  SOURCES test/failure_test.cpp test/fake_server.cpp test/hostile_server_test.cpp
          test/cache_failure_test.cpp
  DEPS coco_llm
  LABELS integration)

# The node over memq:// with a scripted server: request/reply, malformed requests.
coco_gtest(NAME llm_node_test
  SOURCES test/node_test.cpp test/fake_server.cpp
  DEPS coco_llm_node
  LABELS integration)

# Real local model servers from .venv (skips with a message if they are not installed).
coco_gtest(NAME llm_real_model_test
  SOURCES test/real_model_test.cpp
  DEPS coco_llm
  LABELS llm
  TIMEOUT 600)

# The MCQA prior through the real OpenAI protocol against the stand-in for a hosted model
# (model_servers/standin_server.py, started by the test on a free port with a synthetic table).
coco_gtest(NAME llm_standin_test
  SOURCES test/standin_test.cpp
  DEPS coco_llm
  LABELS integration)
