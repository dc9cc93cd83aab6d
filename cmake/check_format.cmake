# ctest Style.CodeFollowsClangFormat: every C++ file of the project is formatted as .clang-format says.
# cmake -DCLANG_FORMAT=clang-format-14 -DROOT=<source dir> -P check_format.cmake
file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/include/*.hpp ${ROOT}/src/*.cpp ${ROOT}/src/*.hpp ${ROOT}/tests/*.cpp
     ${ROOT}/tests/*.hpp ${ROOT}/benchmarks/*.cpp)
list(LENGTH files n)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${files} WORKING_DIRECTORY ${ROOT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${err}\nnot formatted as .clang-format says (run: clang-format-14 -i FILE)")
endif()
message(STATUS "${n} files follow .clang-format")
