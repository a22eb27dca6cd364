# Integration and end-to-end tests that start real processes.
add_subdirectory(action_table)
coco_script_test(NAME launch_supervisor
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/launch_test.sh
  LABELS integration TIMEOUT 180)
coco_script_test(NAME lcm_spy
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/lcm_spy_test.sh
  LABELS integration TIMEOUT 180)
coco_script_test(NAME plots_quality
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/plots_quality_test.sh
  LABELS unit TIMEOUT 120)
# scripts/test.sh fails on a skipped test unless COCO_ALLOW_SKIPS=1 (a tiny project of its own).
coco_script_test(NAME test_sh_skips
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/test_sh_skips_test.sh
  LABELS unit TIMEOUT 60)
# The docs' tables and values regenerated from the committed per-episode data (docs/data/)
# must match docs/ as committed; a changed digit must fail (scripts/docs/gen_docs.py --check).
coco_script_test(NAME docs_tables
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/docs_tables_test.sh
  LABELS integration TIMEOUT 300)
coco_script_test(NAME standin_config
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/standin_config_test.sh
  LABELS unit TIMEOUT 60)
# The stand-in for a hosted model (modules/llm/model_servers/standin_server.py): schema, quality,
# determinism, validation, over HTTP on 127.0.0.1 (standard-library Python only).
coco_script_test(NAME standin_server
  COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_SOURCE_DIR}/modules/llm/model_servers
          -p test_standin_server.py -v
  LABELS unit TIMEOUT 120)

# End-to-end: the whole simulated stack (needs the offline model servers from setup).
coco_script_test(NAME e2e_demo_methods
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/demo_methods_test.sh LABELS e2e TIMEOUT 1200)
coco_script_test(NAME e2e_equivalence
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/equivalence_test.sh comodel LABELS e2e TIMEOUT 900)
coco_script_test(NAME e2e_log_replay
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/log_replay_test.sh mcqa_comodel LABELS e2e TIMEOUT 900)
# The chaos soak's bad network (root): loss, delay, duplication and reordering as asked.
coco_script_test(NAME netem
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/netem_test.sh LABELS integration TIMEOUT 120)
# The recorder bounds what it leaves on disk however often it is killed (root: udpm traffic in
# a private namespace).
coco_script_test(NAME record
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/record_test.sh LABELS integration TIMEOUT 60)
coco_script_test(NAME malformed_messages
  COMMAND ${CMAKE_SOURCE_DIR}/tests/integration/malformed_messages_test.sh LABELS integration TIMEOUT 180)
coco_script_test(NAME e2e_fault_injection
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/fault_injection_test.sh 6 LABELS e2e TIMEOUT 1500)
# The short soak: a few tasks over households loaded by the running simulator, two floods
# (scripts/soak.sh; the long run is in docs/reliability.md).
coco_script_test(NAME e2e_soak
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/soak_test.sh 6 LABELS e2e TIMEOUT 300)
# The short chaos soak (root): loss, delay, duplication and reordering, one kill and a full
# state disk while a few tasks run (scripts/soak.sh --chaos; the long runs in docs/reliability.md).
coco_script_test(NAME e2e_chaos
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/chaos_test.sh 6 LABELS e2e TIMEOUT 600)
# The shrink of a prior calibration chosen on val episodes, against the stand-in server.
coco_script_test(NAME e2e_choose_shrink
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/choose_shrink_test.sh LABELS e2e TIMEOUT 300)
# A real Slurm array of a small sweep on this machine (munged, slurmctld, slurmd started by the
# test in a temporary folder) against a one-process run of the same sweep.
coco_script_test(NAME e2e_slurm_array
  COMMAND ${CMAKE_SOURCE_DIR}/tests/slurm/slurm_array_test.sh LABELS e2e TIMEOUT 420)
# The benchmark fails loudly: --max-fallbacks with its servers down, --version, range errors.
coco_script_test(NAME e2e_bench_fail_loudly
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/bench_fail_loudly_test.sh LABELS e2e TIMEOUT 120)
# Model-server faults (slow, down, garbage): a misbehaving server of its own, no real models.
coco_script_test(NAME e2e_model_fault
  COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/model_fault_test.sh LABELS e2e TIMEOUT 300)

# libFuzzer targets (only with -DCOCO_FUZZ=ON and clang; scripts/fuzz.sh)
add_subdirectory(fuzz)

# cmake --install into a temporary prefix, a find_package(coco) consumer built and run
# against it, an installed binary run on the installed config (docs/install.md).
coco_script_test(NAME install_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
  LABELS integration TIMEOUT 300)
# The installed runtime runs the robot (issue 35): the default scenario from the installed
# files alone, as an unprivileged user; nothing written under the prefix (docs/install.md).
coco_script_test(NAME install_runs_robot
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/installed_run_test.sh
  LABELS e2e TIMEOUT 600)
