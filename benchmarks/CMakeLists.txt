add_executable(conisim_microbench dynamics_bench.cpp)
target_link_libraries(conisim_microbench PRIVATE conisim::dynamics benchmark::benchmark benchmark::benchmark_main)
conisim_settings(conisim_microbench)
