# A planner and a controller for conisim, built outside conisim's tree against an installed
# conisim (docs/extending.md):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<conisim's install prefix> && cmake --build build
# gives build/libconisim_apf.so, which a scenario names as planner.plugin.library.
cmake_minimum_required(VERSION 3.16)
# C as well: conisim's package re-finds HDF5 with its C component.
project(conisim_apf LANGUAGES C CXX)

# A plugin runs only in the conisim it was compiled against: the package's version is exact.
find_package(conisim REQUIRED)

add_library(conisim_apf MODULE plugin.cpp)
target_link_libraries(conisim_apf PRIVATE conisim::planning conisim::control)
# Only the two manifest functions are exported; everything else stays inside the library.
set_target_properties(conisim_apf PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON PREFIX lib)
