# The `conisim` Python package: the native module _conisim (pybind11) beside the package's Python
# files, all in build/python/conisim, so `PYTHONPATH=build/python /usr/bin/python3 -c "import
# conisim"` works from the build tree (docs/python.md).
set(CONISIM_PY_DIR ${CMAKE_BINARY_DIR}/python/conisim)
pybind11_add_module(_conisim MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/src/python/module.cpp)
target_link_libraries(_conisim PRIVATE conisim::campaign conisim::sim conisim::config conisim::io conisim::pybridge)
conisim_settings(_conisim)
set_target_properties(_conisim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CONISIM_PY_DIR})
file(GLOB CONISIM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/conisim/*.py)
foreach(f ${CONISIM_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CONISIM_PY_DIR}/${name} COPYONLY)
endforeach()
