# Generated sources: build facts (every build) and the YAML files embedded in the binary.
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(conisim_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/io/build_info.cpp.in
          -DOUT=${GEN}/build_info.cpp -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -DARCH=${CONISIM_BUILD_ARCH}
          -P ${PROJECT_SOURCE_DIR}/cmake/gen_build_info.cmake
  BYPRODUCTS ${GEN}/build_info.cpp VERBATIM
  COMMENT "conisim build info")

file(GLOB CONISIM_EMBEDDED CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.yaml ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
add_custom_command(OUTPUT ${GEN}/embedded_files.cpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${GEN}/embedded_files.cpp
          "-DFILES=${CONISIM_EMBEDDED}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${CONISIM_EMBEDDED} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake VERBATIM
  COMMENT "embedding configs/ and scenarios/")

# Layers, bottom up (docs/architecture.md). The UAV side (msgs, perception, planning, control, mpc,
# stack) never links the truth side (world, sensors, ugv, sim) or the YAML loader (config):
# conisim_check_truth_wall below and the Wall.* ctest enforce it.
# The shared vocabulary: field visitors, enum label tables, error types.
# The version plugins are checked against (core/plugin_library.hpp), a header installed with the rest.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/conisim/version.hpp @ONLY)
conisim_component(core SOURCES core/fields.cpp core/error.cpp core/input_file.cpp core/simd.cpp core/sha256.cpp
                  core/plugin_library.cpp core/foreign_code.cpp DEPENDS ${CMAKE_DL_LIBS})
conisim_component(math SOURCES math/rng.cpp math/stats.cpp math/bunch_kaufman.cpp DEPENDS conisim::core Eigen3::Eigen)
conisim_component(dynamics SOURCES dynamics/quadrotor.cpp dynamics/ugv.cpp dynamics/relative.cpp
                  DEPENDS conisim::math)
# UAV side.
conisim_component(control SOURCES control/command_schedule.cpp control/controller.cpp
                  DEPENDS conisim::dynamics)
conisim_component(perception SOURCES perception/frame_assembly.cpp DEPENDS conisim::dynamics)
# Planners: one line each (planning/registry.hpp); their order is the registry's.
conisim_planner_sources(TAG coni_oa SOURCES planning/coni_oa.cpp)
conisim_planner_sources(TAG none SOURCES planning/goal_planner.cpp)
conisim_planner_sources(TAG ego_planner SOURCES planning/ego_planner.cpp)
conisim_planner_sources(TAG velocity_obstacles SOURCES planning/velocity_obstacles.cpp)
conisim_planner_sources(TAG python SOURCES planning/python_entry.cpp)
conisim_planner_sources(TAG plugin SOURCES planning/plugin_planner.cpp)
conisim_planner_registration(${GEN}/registered_planners.cpp CONISIM_PLANNER_FILES)
conisim_component(planning SOURCES ${CONISIM_PLANNER_FILES} planning/registry.cpp ${GEN}/registered_planners.cpp
                  planning/coni_oa_calibration.cpp planning/task.cpp planning/reference.cpp planning/grid_map.cpp
                  DEPENDS conisim::dynamics PRIVATE_DEPENDS lbfgs::lbfgs)
conisim_component(mpc SOURCES mpc/condensed.cpp mpc/nmpc_solver.cpp mpc/ipopt_process.cpp mpc/dense_ma27.cpp mpc/mpc_controller.cpp
                  DEPENDS conisim::control conisim::dynamics PRIVATE_DEPENDS PkgConfig::IPOPT)
# Its Ipopt TNLP lives in an anonymous namespace and is a member of NmpcSolver::Impl: inside a
# unity source GCC would warn (-Wsubobject-linkage), as if it came from a header.
set_source_files_properties(mpc/nmpc_solver.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
conisim_component(stack SOURCES stack/uav_stack.cpp
                  DEPENDS conisim::perception conisim::planning conisim::control conisim::mpc)
# Truth side.
conisim_component(world SOURCES world/primitives.cpp world/world.cpp world/clearance.cpp
                  DEPENDS conisim::math PRIVATE_DEPENDS fcl ccd octomap octomath)
target_link_libraries(conisim_world PUBLIC octomap octomath)  # World hands out its OcTree
conisim_component(sensors SOURCES sensors/scan_pattern.cpp sensors/raycaster.cpp sensors/lidar.cpp sensors/faults.cpp
                  DEPENDS conisim::world conisim::dynamics)
conisim_component(ugv SOURCES ugv/driver.cpp DEPENDS conisim::world conisim::dynamics conisim::control)
# Configuration, output, the trial and campaigns.
conisim_component(config SOURCES config/loader.cpp config/scenario.cpp ${GEN}/embedded_files.cpp
                  DEPENDS conisim::dynamics conisim::control conisim::world conisim::sensors conisim::perception
                          conisim::planning conisim::mpc conisim::ugv
                  PRIVATE_DEPENDS yaml-cpp)
conisim_component(io SOURCES io/h5.cpp io/host.cpp io/json.cpp io/output_file.cpp io/pointcloud.cpp ${GEN}/build_info.cpp
                  DEPENDS conisim::core Eigen3::Eigen PRIVATE_DEPENDS hdf5::hdf5_cpp hdf5::hdf5)
add_dependencies(conisim_io conisim_build_info_gen)
# Recordings for the field's viewers: MCAP with ROS 2 messages (docs/visualisation.md).
conisim_component(export SOURCES export/mcap.cpp export/ros2_msgs.cpp export/run_mcap.cpp
                  DEPENDS conisim::io conisim::core Eigen3::Eigen PRIVATE_DEPENDS PkgConfig::ZSTD ZLIB::ZLIB)
conisim_component(sim SOURCES sim/trial_metrics.cpp sim/plant.cpp sim/trial_monitor.cpp sim/simulation.cpp sim/run.cpp
                  DEPENDS conisim::config conisim::stack conisim::ugv conisim::dynamics conisim::io conisim::world
                          conisim::sensors)
# Campaigns: the campaign file and its expansion, the journal, campaign.h5, the worker pool, the
# runner, merge, replay, the table and the regression floors. It runs trials (sim); sim never sees it.
conisim_component(campaign SOURCES campaign/spec.cpp campaign/records.cpp campaign/journal.cpp campaign/campaign_file.cpp
                          campaign/worker_pool.cpp campaign/runner.cpp campaign/merge.cpp campaign/replay.cpp
                          campaign/table.cpp campaign/regression.cpp
                  DEPENDS conisim::sim conisim::io conisim::config conisim::math PRIVATE_DEPENDS ZLIB::ZLIB)
# libFuzzer's coverage feedback (CONISIM_FUZZ) on the readers the tests/fuzz harnesses call, and
# not on the rest: counters and comparison hooks in the closed loop (NMPC, planners, ray casting)
# made the instrumented suite about a third slower (docs/robustness.md, "Measured").
set(CONISIM_FUZZ_READERS core/fields.cpp config/loader.cpp config/scenario.cpp io/h5.cpp io/pointcloud.cpp io/json.cpp
    sensors/scan_pattern.cpp world/world.cpp world/primitives.cpp campaign/spec.cpp campaign/records.cpp
    campaign/journal.cpp campaign/campaign_file.cpp campaign/table.cpp)
if(CONISIM_FUZZ)
  set_source_files_properties(${CONISIM_FUZZ_READERS} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
conisim_component(deps SOURCES deps/libraries.cpp
                  PRIVATE_DEPENDS fcl ccd octomap octomath PkgConfig::IPOPT lbfgs::lbfgs yaml-cpp hdf5::hdf5 CLI11::CLI11
                                  Eigen3::Eigen)
target_compile_definitions(conisim_deps PRIVATE CONISIM_OCTOMAP_VERSION="${octomap_VERSION}"
                           CONISIM_YAMLCPP_VERSION="${yaml-cpp_VERSION}" CONISIM_LBFGS_VERSION="${CONISIM_LBFGS_PKG_VERSION}")
target_include_directories(conisim_deps PRIVATE ${HDF5_INCLUDE_DIRS})

# planner.type python (src/pybridge): the planner that calls a Python function. The executable
# embeds an interpreter (pybind11::embed, libpython); the Python module uses the running one.
if(CONISIM_PYTHON)
  conisim_component(pybridge SOURCES pybridge/python_planner.cpp DEPENDS conisim::planning PRIVATE_DEPENDS pybind11::pybind11)
endif()

add_library(conisim_cli_lib STATIC cli/commands.cpp cli/common.cpp cli/cmd_version.cpp cli/cmd_run.cpp cli/cmd_world.cpp
            cli/cmd_lidar.cpp cli/cmd_calibrate.cpp cli/cmd_campaign.cpp cli/cmd_regress.cpp cli/cmd_merge.cpp
            cli/cmd_table.cpp cli/cmd_plan.cpp cli/cmd_bench.cpp cli/cmd_export.cpp
            cli/bench/registry.cpp cli/bench/printer.cpp cli/bench/support.cpp cli/bench/physics.cpp cli/bench/lidar.cpp
            cli/bench/planner.cpp cli/bench/gridmap.cpp cli/bench/mpc.cpp cli/bench/trial.cpp cli/bench/campaign.cpp
            cli/bench/scale.cpp cli/bench/export.cpp cli/bench/simd.cpp)
target_include_directories(conisim_cli_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(conisim_cli_lib PUBLIC conisim::campaign conisim::sim conisim::deps conisim::planning conisim::export
                                              CLI11::CLI11)
if(CONISIM_PYTHON)
  target_link_libraries(conisim_cli_lib PUBLIC conisim::pybridge pybind11::embed)
  target_compile_definitions(conisim_cli_lib PRIVATE CONISIM_WITH_PYTHON=1)
endif()
conisim_settings(conisim_cli_lib)
conisim_unity(conisim_cli_lib)
# CLI11 is header-only and its parsing was about half of each command file's compile time.
target_precompile_headers(conisim_cli_lib PRIVATE <CLI/CLI.hpp> <Eigen/Dense> <filesystem> <iostream> <sstream> <string>
                          <vector>)
add_executable(conisim cli/main.cpp)
target_link_libraries(conisim PRIVATE conisim_cli_lib)
if(CONISIM_ALLOCATOR_USED STREQUAL "jemalloc")
  # Before libc on the link line, so every malloc of the process (Ipopt's too) is jemalloc's.
  target_link_libraries(conisim PRIVATE ${JEMALLOC_LIBRARY})
endif()
conisim_settings(conisim)
set_target_properties(conisim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The truth wall at link level: no UAV-side library may link, directly or through another, a
# truth-side one, the YAML loader or a library that models the world. (tests/wall checks includes.)
function(conisim_link_closure target out)
  set(seen "")
  set(pending ${target})
  while(pending)
    list(POP_FRONT pending t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    get_target_property(real ${t} ALIASED_TARGET)
    if(real)
      set(t ${real})
    endif()
    list(APPEND seen ${t})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(deps ${t} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(deps ${t} LINK_LIBRARIES)
    endif()
    foreach(d IN LISTS deps)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
      list(APPEND pending ${d})
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
foreach(uav_side conisim_control conisim_perception conisim_planning conisim_mpc conisim_stack)
  conisim_link_closure(${uav_side} closure)
  foreach(truth conisim_world conisim_sensors conisim_ugv conisim_sim conisim_config conisim_io yaml-cpp fcl octomap
                octomath)
    if(truth IN_LIST closure)
      message(FATAL_ERROR "truth wall: UAV-side ${uav_side} links ${truth} (docs/architecture.md)")
    endif()
  endforeach()
endforeach()
