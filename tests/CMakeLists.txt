include(GoogleTest)

# conisim_test(<dir>/<unit>_test.cpp [CLOSED_LOOP] LIBS ...): one test executable per unit.
# CLOSED_LOOP: its tests fly trials; ctest -j starts them first (COST), so that on a fresh clone
# (no timings from an earlier run) no minute-long instrumented trial starts last on one core.
function(conisim_test source)
  cmake_parse_arguments(T "CLOSED_LOOP" "" "LIBS" ${ARGN})
  set(cost 0)
  set(env "")
  if(T_CLOSED_LOOP)
    set(cost 100)
    # Under ASan (scripts/sanitize.sh), the closed-loop trials run without use-after-return
    # detection: its fake stacks made them about 30 % slower (docs/robustness.md, "What CI pays"),
    # and every function they run is checked with it by the unit tests and the fuzzers.
    set(env "ASAN_OPTIONS=string_append::detect_stack_use_after_return=0")
  endif()
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  set(target ${dir}_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE CONISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             CONISIM_BINARY="$<TARGET_FILE:conisim>" CONISIM_ALLOCATOR_USED="${CONISIM_ALLOCATOR_USED}")
  conisim_settings(${target})
  # One precompiled header for every test executable (GoogleTest, Eigen, the standard library),
  # parsed once by the first test target instead of once per test file (docs/building.md).
  get_property(pch_host GLOBAL PROPERTY CONISIM_TEST_PCH_HOST)
  if(pch_host)
    target_precompile_headers(${target} REUSE_FROM ${pch_host})
  else()
    target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <Eigen/Dense> <Eigen/Geometry> <filesystem> <fstream>
                              <sstream> <string> <vector>)
    set_property(GLOBAL PROPERTY CONISIM_TEST_PCH_HOST ${target})
  endif()
  gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${dir} COST ${cost} ENVIRONMENT_MODIFICATION "${env}")
endfunction()

conisim_test(core/simd_test.cpp LIBS conisim::core Eigen3::Eigen)
conisim_test(math/rotation_test.cpp LIBS conisim::math)
conisim_test(math/rng_test.cpp LIBS conisim::math)
conisim_test(math/stats_test.cpp LIBS conisim::math)
conisim_test(math/bunch_kaufman_test.cpp LIBS conisim::math)
conisim_test(dynamics/noninertial_model_test.cpp LIBS conisim::dynamics)
conisim_test(dynamics/quadrotor_test.cpp LIBS conisim::dynamics)
conisim_test(dynamics/ugv_test.cpp LIBS conisim::dynamics)
conisim_test(dynamics/relative_test.cpp LIBS conisim::dynamics)
conisim_test(control/command_schedule_test.cpp LIBS conisim::control)
conisim_test(config/loader_test.cpp LIBS conisim::config)
conisim_test(config/configuration_docs_test.cpp LIBS conisim::config)
conisim_test(io/h5_test.cpp LIBS conisim::io)
conisim_test(io/pointcloud_test.cpp LIBS conisim::io)
conisim_test(io/json_test.cpp LIBS conisim::io)
conisim_test(io/output_file_test.cpp LIBS conisim::io)
conisim_test(world/primitives_test.cpp LIBS conisim::world)
conisim_test(world/world_test.cpp LIBS conisim::world conisim::config)
conisim_test(world/clearance_test.cpp LIBS conisim::world)
conisim_test(sensors/scan_pattern_test.cpp LIBS conisim::sensors)
conisim_test(sensors/raycaster_test.cpp LIBS conisim::sensors)
conisim_test(sensors/lidar_test.cpp LIBS conisim::sensors)
conisim_test(perception/frame_assembly_test.cpp LIBS conisim::perception)
conisim_test(planning/coni_oa_test.cpp LIBS conisim::planning)
conisim_test(planning/registry_test.cpp LIBS conisim::planning)
conisim_test(planning/coni_oa_calibration_test.cpp LIBS conisim::planning)
conisim_test(planning/coni_oa_dynamic_test.cpp LIBS conisim::planning)
conisim_test(sim/simulation_test.cpp CLOSED_LOOP LIBS conisim::sim)
conisim_test(sim/run_test.cpp CLOSED_LOOP LIBS conisim::sim)
conisim_test(sim/trial_metrics_test.cpp LIBS conisim::sim)
conisim_test(sim/trial_monitor_test.cpp CLOSED_LOOP LIBS conisim::sim)
conisim_test(deps/libraries_test.cpp LIBS conisim::deps)
conisim_test(cli/cli_test.cpp CLOSED_LOOP LIBS conisim::io)
add_dependencies(cli_cli_test conisim)
conisim_test(mpc/nmpc_test.cpp LIBS conisim::mpc)
conisim_test(mpc/ipopt_process_test.cpp LIBS conisim::mpc)
conisim_test(mpc/dense_ma27_test.cpp LIBS conisim::mpc conisim::math)
conisim_test(mpc/mpc_controller_test.cpp CLOSED_LOOP LIBS conisim::sim conisim::mpc)
conisim_test(ugv/driver_test.cpp CLOSED_LOOP LIBS conisim::sim)
conisim_test(planning/grid_map_test.cpp LIBS conisim::planning)
conisim_test(planning/velocity_obstacles_test.cpp LIBS conisim::planning)
conisim_test(planning/ego_planner_test.cpp LIBS conisim::planning)
# The campaign component, one test file per unit (the runner's, merge's and replay's tests run the CLI too).
conisim_test(campaign/spec_test.cpp LIBS conisim::campaign)
conisim_test(campaign/records_test.cpp LIBS conisim::campaign)
conisim_test(campaign/journal_test.cpp LIBS conisim::campaign)
conisim_test(campaign/worker_pool_test.cpp LIBS conisim::campaign)
conisim_test(campaign/campaign_file_test.cpp CLOSED_LOOP LIBS conisim::campaign conisim::io)
conisim_test(campaign/runner_test.cpp CLOSED_LOOP LIBS conisim::campaign conisim::io)
add_dependencies(campaign_runner_test conisim)
conisim_test(campaign/merge_test.cpp CLOSED_LOOP LIBS conisim::campaign conisim::io)
conisim_test(campaign/replay_test.cpp CLOSED_LOOP LIBS conisim::campaign conisim::io)
add_dependencies(campaign_replay_test conisim)
conisim_test(campaign/table_test.cpp LIBS conisim::campaign conisim::io)
conisim_test(campaign/regression_test.cpp LIBS conisim::campaign)

# The CI regression on success rates (tests/regression/README.md): a reduced campaign, then its
# success counts per planner against the stored floors. The campaign restarts from scratch.
add_test(NAME Regression.Campaign
         COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/../regression' && exec '$<TARGET_FILE:conisim>' campaign '${PROJECT_SOURCE_DIR}/tests/regression/regression.yaml' --out '${CMAKE_CURRENT_BINARY_DIR}/../regression' -j 2")
set_tests_properties(Regression.Campaign PROPERTIES FIXTURES_SETUP regression_campaign LABELS regression TIMEOUT 900 RUN_SERIAL TRUE)
# Table I's rule (the UAV's sphere within 0.1 m), re-scored from the run's centre rule; then the
# paper protocol's rule (the UAV's centre within 0.1 m), as run.
add_test(NAME Regression.SuccessRatesAtOrAboveFloors
         COMMAND conisim regress ${CMAKE_CURRENT_BINARY_DIR}/../regression/campaign.h5
                 --floors ${PROJECT_SOURCE_DIR}/tests/regression/floors.yaml --collision sphere --margin 0.1)
set_tests_properties(Regression.SuccessRatesAtOrAboveFloors PROPERTIES FIXTURES_REQUIRED regression_campaign LABELS regression)
add_test(NAME Regression.PaperProtocolScoringAtOrAboveFloors
         COMMAND conisim regress ${CMAKE_CURRENT_BINARY_DIR}/../regression/campaign.h5
                 --floors ${PROJECT_SOURCE_DIR}/tests/regression/floors_paper_protocol.yaml)
set_tests_properties(Regression.PaperProtocolScoringAtOrAboveFloors PROPERTIES FIXTURES_REQUIRED regression_campaign LABELS regression)
# The plots of a campaign file (Debian's python3 with matplotlib and h5py: scripts/common.sh installs them).
add_test(NAME Plots.CampaignPlotsAreWritten
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/plot_campaign.py ${CMAKE_CURRENT_BINARY_DIR}/../regression/campaign.h5
                 --out ${CMAKE_CURRENT_BINARY_DIR}/../regression/plots --conisim $<TARGET_FILE:conisim>)
set_tests_properties(Plots.CampaignPlotsAreWritten PROPERTIES FIXTURES_REQUIRED regression_campaign LABELS regression
                     PASS_REGULAR_EXPRESSION "success_rates.png.*clearance.png.*compute_times.png")
# docs/fidelity.md's figure of the published CoNi-OA at a point at rest (results/pillar_at_rest):
# the three runs and the plot, with the published form's collision checked in its run's summary.
set(_pillar_dir ${CMAKE_CURRENT_BINARY_DIR}/../pillar_at_rest)
add_test(NAME Plots.PillarAtRestFigureShowsThePublishedFieldColliding
         COMMAND sh -c "set -e; mkdir -p '${_pillar_dir}'; cd '${PROJECT_SOURCE_DIR}'; \
c='$<TARGET_FILE:conisim>'; \
\"$c\" run scenarios/pillar_on_path.yaml --set planner.type=none --out '${_pillar_dir}/none.h5' --json > '${_pillar_dir}/none.json'; \
\"$c\" run scenarios/pillar_on_path.yaml --set planner.coni_oa.paper_form=true --out '${_pillar_dir}/paper.h5' --json > '${_pillar_dir}/paper.json'; \
\"$c\" run scenarios/pillar_on_path.yaml --out '${_pillar_dir}/escape.h5' --json > '${_pillar_dir}/escape.json'; \
grep -q '\"outcome\":\"collision\"' '${_pillar_dir}/paper.json'; grep -q '\"outcome\":\"completed\"' '${_pillar_dir}/escape.json'; \
/usr/bin/python3 scripts/plot_pillar_at_rest.py '${_pillar_dir}/none.h5:none' '${_pillar_dir}/paper.h5:published' \
  '${_pillar_dir}/escape.h5:escape' --out '${_pillar_dir}/pillar_at_rest.png'")
set_tests_properties(Plots.PillarAtRestFigureShowsThePublishedFieldColliding PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*pillar_at_rest.png")
conisim_test(sim/faults_test.cpp CLOSED_LOOP LIBS conisim::sim)
# The MCAP export read by readers that are not conisim's (npm packages of tests/node, installed by
# scripts/test.sh): counts, schemas, every message decoded, a PointCloud2 and transforms against the
# HDF5 file, every CRC.
add_test(NAME Export.McapOfTheDefaultTrialIsReadByIndependentReaders
         COMMAND ${PROJECT_SOURCE_DIR}/tests/node/mcap_export_test.sh $<TARGET_FILE:conisim> ${CMAKE_CURRENT_BINARY_DIR}/../mcap_export)
set_tests_properties(Export.McapOfTheDefaultTrialIsReadByIndependentReaders PROPERTIES
                     PASS_REGULAR_EXPRESSION "ok: .*every CRC valid.*ok: .*every CRC valid.*ok: .*every CRC valid" TIMEOUT 300)
# scripts/render_trial.py: the MP4's frame count and duration from ffprobe (Debian's ffmpeg). The
# script derives the expected count from the run's own time axis: a clang build reaches the UGV's
# goal at a different time than g++ (rounding in the closed loop), so no count is fixed here.
add_test(NAME Render.TrialVideoHasTheFrameCountAndDurationItsSpeedGives
         COMMAND ${PROJECT_SOURCE_DIR}/tests/render/render_trial_test.sh $<TARGET_FILE:conisim> ${CMAKE_CURRENT_BINARY_DIR}/../render_trial)
set_tests_properties(Render.TrialVideoHasTheFrameCountAndDurationItsSpeedGives PROPERTIES PASS_REGULAR_EXPRESSION "ok: [0-9]+ frames"
                     TIMEOUT 300)
# The kernels' vector variants change no bit of a trial (tests/simd/run_levels_test.sh).
add_test(NAME Simd.TrialsAtEveryLevelWriteIdenticalRunFiles
         COMMAND ${PROJECT_SOURCE_DIR}/tests/simd/run_levels_test.sh $<TARGET_FILE:conisim> ${CMAKE_CURRENT_BINARY_DIR}/../simd_levels)
set_tests_properties(Simd.TrialsAtEveryLevelWriteIdenticalRunFiles PROPERTIES
                     PASS_REGULAR_EXPRESSION "ok: coni_oa at [a-z0-9]+ identical|ok: only the baseline" LABELS sim TIMEOUT 600)
# The Python module (docs/python.md): pytest from Debian (python3-pytest) on Debian's interpreter.
if(CONISIM_PYTHON)
  foreach(suite module env)
    string(SUBSTRING ${suite} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${suite} 1 -1 rest)
    add_test(NAME Python.${first}${rest}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python/test_${suite}.py)
    set_tests_properties(Python.${first}${rest} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tests/python;CONISIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};CONISIM_BINARY=$<TARGET_FILE:conisim>"
      PASS_REGULAR_EXPRESSION "[0-9]+ passed" FAIL_REGULAR_EXPRESSION "[0-9]+ (failed|error)")
  endforeach()
endif()
conisim_test(export/mcap_test.cpp LIBS conisim::export PkgConfig::ZSTD ZLIB::ZLIB)
conisim_test(export/ros2_msgs_test.cpp LIBS conisim::export)

# Fuzz harnesses (tests/fuzz/README.md): with CONISIM_FUZZ they are libFuzzer binaries that
# scripts/sanitize.sh runs for a bounded time; in every build each runs its seed corpus and its
# kept crashers as a regression test.
add_subdirectory(fuzz)
conisim_test(wall/truth_wall_test.cpp)
# The hostile-input suite: the conisim binary against environments that break a promise (docs/robustness.md).
conisim_test(hostile/hostile_test.cpp)
add_dependencies(hostile_hostile_test conisim)

# The code follows .clang-format (scripts/install-deps.sh installs clang-format 14).
find_program(CONISIM_CLANG_FORMAT NAMES clang-format-14)
if(CONISIM_CLANG_FORMAT)
  add_test(NAME Style.CodeFollowsClangFormat
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CONISIM_CLANG_FORMAT} -DROOT=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
  set_tests_properties(Style.CodeFollowsClangFormat PROPERTIES LABELS style)
endif()

# Plugins (tests/plugin): the out-of-tree example built in the tree too, a plugin that misbehaves
# on request, and one that claims another conisim version. MODULE libraries, loaded by path.
function(conisim_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE conisim::planning conisim::control)
  conisim_settings(${name})
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()
conisim_test_plugin(conisim_apf_intree ${PROJECT_SOURCE_DIR}/examples/out_of_tree_planner/plugin.cpp)
conisim_test_plugin(conisim_misbehaving_plugin plugin/misbehaving_plugin.cpp)
conisim_test_plugin(conisim_other_version_plugin plugin/other_version_plugin.cpp)
conisim_test(plugin/plugin_test.cpp CLOSED_LOOP LIBS conisim::campaign conisim::sim conisim::config conisim::mpc)
add_dependencies(plugin_plugin_test conisim_apf_intree conisim_misbehaving_plugin conisim_other_version_plugin)
target_compile_definitions(plugin_plugin_test PRIVATE CONISIM_WITH_PYTHON_BRIDGE=$<BOOL:${CONISIM_PYTHON}>
                           APF_PLUGIN="$<TARGET_FILE:conisim_apf_intree>"
                           MISBEHAVING_PLUGIN="$<TARGET_FILE:conisim_misbehaving_plugin>"
                           OTHER_VERSION_PLUGIN="$<TARGET_FILE:conisim_other_version_plugin>")
conisim_test(core/sha256_test.cpp LIBS conisim::core)

# The install and an out-of-tree plugin built against it, flown in a small campaign
# (tests/install/test_install.sh; docs/extending.md). Needs the whole build (the installed files).
add_test(NAME Install.AnOutOfTreePluginBuildsAgainstTheInstallAndFliesBesideConiOa
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.AnOutOfTreePluginBuildsAgainstTheInstallAndFliesBesideConiOa PROPERTIES
                     LABELS install TIMEOUT 900 COST 100 PASS_REGULAR_EXPRESSION "12 trials ran")
