add_library(reyes_test_util STATIC test_util.cpp sl/sl_test_util.cpp)
target_link_libraries(reyes_test_util PUBLIC reyes_core GTest::gtest)
target_compile_definitions(reyes_test_util PUBLIC
  REYES_TEST_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  REYES_SHARED_SCENES_DIR="${PROJECT_SOURCE_DIR}/../shared/scenes")

set(REYES_UNIT_TESTS
  rib_parser_test
  params_test
  scene_builder_test
  shapes_test
  nurbs_test
  triangulate_test
  image_analytic_test
  determinism_test
  shared_scenes_test
  bundle_test
  motion_dof_test
  stiff_scenes_test
  image_compare_test
  fuzz_regressions_test
  sl_vm_test
  sl_image_test
  sl_compiler_test
  sl_standard_shaders_test
  sl_preprocess_test
  sl_compile_cache_test
  solids_test
  shadeops_numeric_test
  texture_test
  aov_test
  deep_test
  subdiv_test
  points_test
  blobby_test
  curves_test
  detail_test
  grid_cache_test
  split_cache_test
  watertight_test
  claim_scan_test
  claim_values_test
  gaussian_weights_test
  resolve_test
  sample_jitter_test
  display_encoder_test
)
include(GoogleTest)
# deep_test reads deep images back with OpenEXR itself.
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
foreach(t ${REYES_UNIT_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE reyes_test_util GTest::gtest_main)
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
target_link_libraries(deep_test PRIVATE PkgConfig::OPENEXR)
# The scalar reference of the hider's SIMD values, in the same arithmetic (no fused multiply-adds).
set_source_files_properties(claim_values_test.cpp gaussian_weights_test.cpp resolve_test.cpp
  sample_jitter_test.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)

add_executable(make_tasks_test make_tasks_test.cpp)
target_link_libraries(make_tasks_test PRIVATE reyes_coordinator_lib GTest::gtest_main)
gtest_discover_tests(make_tasks_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(job_manager_test job_manager_test.cpp)
target_link_libraries(job_manager_test PRIVATE reyes_coordinator_lib GTest::gtest_main)
gtest_discover_tests(job_manager_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The job store on a full disk (writes wait, in order, and go through when space returns).
add_executable(job_store_test job_store_test.cpp)
target_link_libraries(job_store_test PRIVATE reyes_coordinator_lib GTest::gtest_main)
gtest_discover_tests(job_store_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Hostile input at the edges (tests/security): names, client output paths, coordinator texts
# and pages, the scene-folder rule on both render paths; and real processes.
add_executable(security_units_test security/names_test.cpp security/output_folder_test.cpp
               security/coordinator_edge_test.cpp security/scene_folder_test.cpp
               security/list_pages_test.cpp)
target_link_libraries(security_units_test PRIVATE reyes_cli_lib GTest::gtest_main)
gtest_discover_tests(security_units_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
find_program(REYES_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME security_client_safety
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/security/client_safety_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(security_client_safety PROPERTIES TIMEOUT 300)

add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:reyes> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 300)

# Farm tests with real processes on loopback (coordinator, workers, client; SIGKILL faults;
# the web monitor in headless Chromium, its screenshot checked with Debian's PIL).
find_program(REYES_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME farm_processes
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/farm_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes)
# The longest test by far (its farms wait on leases and heartbeats: 190 s in a release build,
# 515 s under ASan): a high COST makes a fresh ctest (no timing history yet, as in CI) start it
# first, so the rest of the suite runs beside it instead of after it.
set_tests_properties(farm_processes PROPERTIES TIMEOUT 1500 COST 1000)
# Issue 14 item 4: scenes that raise their own limits are analysed in a capped child process;
# the coordinator stays small and a restart does not analyse them again. Not in sanitizer
# builds: their shadow memory needs an unlimited address space, so the memory cap is off.
if(NOT REYES_SANITIZE AND NOT REYES_TSAN)
  add_test(NAME farm_scene_caps
           COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/scene_caps_test.py
                   $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes)
  set_tests_properties(farm_scene_caps PROPERTIES TIMEOUT 300)
endif()
# Issue 14 items 7, 8, 12: forged tiles and scene failures from strangers are refused (the job
# renders to the bytes of --local, no honest worker is marked suspect); watch streams are
# capped. forge_tool is the stranger.
add_executable(forge_tool farm/forge_tool.cpp)
target_link_libraries(forge_tool PRIVATE reyes_core reyes_proto)
add_test(NAME farm_hostile_worker
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/hostile_worker_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes $<TARGET_FILE:forge_tool>)
set_tests_properties(farm_hostile_worker PROPERTIES TIMEOUT 300)
# Issue 15: deep OpenEXR on every render path, and garbage deep pixels from a worker refused.
add_test(NAME farm_deep_exr
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/deep_farm_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes $<TARGET_FILE:forge_tool>)
set_tests_properties(farm_deep_exr PROPERTIES TIMEOUT 300)
# Issue 14: a full data dir (a real tmpfs when it can be mounted, else the reserve flag)
# refuses new work with "data dir full", keeps status and fetch, resumes by itself; blobs
# stream (three concurrent 200 MiB uploads keep the coordinator's peak memory small);
# declared sizes are held to the bytes received. upload_tool is its bare gRPC client.
add_executable(upload_tool farm/upload_tool.cpp)
target_link_libraries(upload_tool PRIVATE reyes_core reyes_proto)
add_test(NAME farm_disk_full
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/disk_full_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes $<TARGET_FILE:upload_tool>)
set_tests_properties(farm_disk_full PROPERTIES TIMEOUT 300)
if(REYES_SANITIZE)
  # ASan's quarantine keeps freed chunks resident, which the peak-memory check would take
  # for blobs held whole: a small quarantine keeps that check meaningful.
  set_tests_properties(farm_disk_full PROPERTIES ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:quarantine_size_mb=4:thread_local_quarantine_size_kb=64")
endif()
# Issue 14: many small jobs on many workers at once (no lease may expire, same bytes as
# --local), and a job failed by lease expiry while its other leases are held (no crash).
# Sanitizer builds run it smaller: their processes are several times slower, and what they
# look for (memory errors under concurrency) needs no full-size load.
if(REYES_SANITIZE OR REYES_TSAN)
  set(REYES_LOAD_ARGS --workers 8 --jobs 6)
endif()
add_test(NAME farm_load
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/load_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes ${REYES_LOAD_ARGS})
set_tests_properties(farm_load PROPERTIES TIMEOUT 600)

# Issue 15: a worker in its own network namespace cut off mid-frame and joined again (same
# bytes, re-lease within the lease timeout); skipped, saying why, without root or namespaces.
add_test(NAME farm_partition
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm/partition_test.py
                 $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(farm_partition PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The error-against-time tool (bench/error_vs_time.py) in its quick mode. It plots with
# Debian's matplotlib, so it runs under the system Python.
add_test(NAME accuracy_tool
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_tool_test.py
                 $<TARGET_FILE:reyes> ${PROJECT_SOURCE_DIR})
set_tests_properties(accuracy_tool PROPERTIES TIMEOUT 900)

# deploy/k8s: what can be validated without a cluster (YAML, images, ports, wiring).
add_test(NAME k8s_manifests
         COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/k8s_manifests_test.py
                 ${PROJECT_SOURCE_DIR})

# The docker-compose farm, really brought up (images from a locally made base image, three
# workers, one killed mid-frame, same bytes as the embedded render). Release builds only:
# the images carry these binaries, and sanitizer runtimes are not in them.
if(NOT REYES_SANITIZE AND NOT REYES_TSAN)
  add_test(NAME compose_farm
           COMMAND ${REYES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compose/compose_test.py
                   $<TARGET_FILE_DIR:reyes> ${PROJECT_SOURCE_DIR})
  set_tests_properties(compose_farm PROPERTIES TIMEOUT 2400 RUN_SERIAL TRUE)
endif()

# The frame benchmark table (bench/frame_table.py) in its quick mode: tiny scenes, one run, a
# few configurations (the farm of real processes too); it must exit 0 and print the table.
# No timing is asserted.
add_test(NAME bench_frame_table_smoke
         COMMAND sh -c "out=$(\"$0\" \"$1\" \"$2\" --quick) && printf '%s\\n' \"$out\" && printf '%s\\n' \"$out\" | grep -q '^| scene | configuration |'"
                 ${REYES_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/bench/frame_table.py $<TARGET_FILE_DIR:reyes>)
# It checks the benchmark script, not the renderer: under the sanitizers its renders run
# without LeakSanitizer, whose exit-time thread stop crashes at random on loaded machines
# ("Tracer caught signal 11", google/sanitizers#1353); the suite's own tests check leaks.
set_tests_properties(bench_frame_table_smoke PROPERTIES TIMEOUT 600
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")

# The farm's plumbing: the tile store, the coordinator's waits, the worker's tile batches.
add_executable(farm_plumbing_test farm_plumbing_test.cpp)
target_link_libraries(farm_plumbing_test PRIVATE reyes_coordinator_lib reyes_worker_lib
                      GTest::gtest_main)
gtest_discover_tests(farm_plumbing_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(block_vector_test block_vector_test.cpp)
target_link_libraries(block_vector_test PRIVATE GTest::gtest_main)
target_include_directories(block_vector_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(block_vector_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
