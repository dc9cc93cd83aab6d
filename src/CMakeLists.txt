# Generated sources: build facts (every build) and the YAML files embedded in the binary.
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(conisim_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/io/build_info.cpp.in
          -DOUT=${GEN}/build_info.cpp -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${PROJECT_SOURCE_DIR}/cmake/gen_build_info.cmake
  BYPRODUCTS ${GEN}/build_info.cpp VERBATIM
  COMMENT "conisim build info")

file(GLOB CONISIM_EMBEDDED CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.yaml ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
add_custom_command(OUTPUT ${GEN}/embedded_files.cpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${GEN}/embedded_files.cpp
          "-DFILES=${CONISIM_EMBEDDED}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${CONISIM_EMBEDDED} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake VERBATIM
  COMMENT "embedding configs/ and scenarios/")

conisim_component(math SOURCES math/rng.cpp math/stats.cpp DEPENDS Eigen3::Eigen)
conisim_component(dynamics SOURCES dynamics/quadrotor.cpp dynamics/ugv.cpp dynamics/relative.cpp
                  DEPENDS conisim::math)
conisim_component(control SOURCES control/command_schedule.cpp control/controller.cpp
                  DEPENDS conisim::dynamics)
conisim_component(world SOURCES world/primitives.cpp world/world.cpp world/clearance.cpp
                  DEPENDS conisim::math PRIVATE_DEPENDS fcl ccd octomap octomath)
target_link_libraries(conisim_world PUBLIC octomap octomath)  # World hands out its OcTree
conisim_component(sensors SOURCES sensors/scan_pattern.cpp sensors/raycaster.cpp sensors/lidar.cpp sensors/faults.cpp
                  DEPENDS conisim::world)
conisim_component(perception SOURCES perception/frame_assembly.cpp DEPENDS conisim::sensors conisim::dynamics)
conisim_component(planning SOURCES planning/coni_oa.cpp planning/task.cpp planning/reference.cpp planning/grid_map.cpp
                  planning/velocity_obstacles.cpp planning/ego_planner.cpp planning/factory.cpp
                  DEPENDS conisim::dynamics PRIVATE_DEPENDS lbfgs::lbfgs)
conisim_component(mpc SOURCES mpc/condensed.cpp mpc/nmpc_solver.cpp mpc/ipopt_process.cpp mpc/mpc_controller.cpp
                  DEPENDS conisim::control conisim::planning conisim::dynamics PRIVATE_DEPENDS PkgConfig::IPOPT)
conisim_component(config SOURCES config/loader.cpp config/scenario.cpp ${GEN}/embedded_files.cpp
                  DEPENDS conisim::dynamics conisim::control conisim::world conisim::sensors conisim::perception
                          conisim::planning conisim::mpc
                  PRIVATE_DEPENDS yaml-cpp)
conisim_component(io SOURCES io/h5.cpp io/host.cpp io/pointcloud.cpp ${GEN}/build_info.cpp
                  DEPENDS Eigen3::Eigen PRIVATE_DEPENDS hdf5::hdf5_cpp hdf5::hdf5)
add_dependencies(conisim_io conisim_build_info_gen)
conisim_component(sim SOURCES sim/simulation.cpp sim/trial_metrics.cpp sim/run.cpp sim/ugv_driver.cpp
                  DEPENDS conisim::config conisim::control conisim::dynamics conisim::io conisim::world
                          conisim::sensors conisim::perception conisim::mpc conisim::planning)
# Campaigns: the campaign file and its expansion, the journal, campaign.h5, the worker pool, the
# runner, merge, replay, the table and the regression floors. It runs trials (sim); sim never sees it.
conisim_component(campaign SOURCES campaign/spec.cpp campaign/records.cpp campaign/journal.cpp campaign/campaign_file.cpp
                          campaign/worker_pool.cpp campaign/runner.cpp campaign/merge.cpp campaign/replay.cpp
                          campaign/table.cpp campaign/regression.cpp
                  DEPENDS conisim::sim conisim::io conisim::config conisim::math)
conisim_component(deps SOURCES deps/libraries.cpp
                  PRIVATE_DEPENDS fcl ccd octomap octomath PkgConfig::IPOPT lbfgs::lbfgs yaml-cpp hdf5::hdf5 CLI11::CLI11
                                  Eigen3::Eigen)
target_compile_definitions(conisim_deps PRIVATE CONISIM_OCTOMAP_VERSION="${octomap_VERSION}"
                           CONISIM_YAMLCPP_VERSION="${yaml-cpp_VERSION}" CONISIM_LBFGS_VERSION="${CONISIM_LBFGS_PKG_VERSION}")
target_include_directories(conisim_deps PRIVATE ${HDF5_INCLUDE_DIRS})

add_library(conisim_cli_lib STATIC cli/commands.cpp cli/bench.cpp)
target_include_directories(conisim_cli_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(conisim_cli_lib PUBLIC conisim::campaign conisim::sim conisim::deps conisim::planning CLI11::CLI11)
conisim_settings(conisim_cli_lib)
add_executable(conisim cli/main.cpp)
target_link_libraries(conisim PRIVATE conisim_cli_lib)
conisim_settings(conisim)
set_target_properties(conisim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
