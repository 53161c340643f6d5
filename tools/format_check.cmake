# ctest clang_format: every C++ source of the project (common, firmware, host,
# tests, tools) already formatted as .clang-format says. Any file that
# clang-format would change fails the test, named with its first difference.
# Reformat with: clang-format -i $(git ls-files '*.cpp' '*.hpp')
# -DCLANG_FORMAT=... -DSOURCE_DIR=...
set(files)
foreach(dir common firmware host tests tools)
  file(GLOB_RECURSE found ${SOURCE_DIR}/${dir}/*.cpp ${SOURCE_DIR}/${dir}/*.hpp)
  list(APPEND files ${found})
endforeach()
list(LENGTH files n)
if(n LESS 100)
  message(FATAL_ERROR "clang_format: only ${n} sources found under ${SOURCE_DIR}")
endif()
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror --style=file ${files}
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  string(REGEX MATCHALL "[^\n]*error: code should be clang-formatted[^\n]*" bad "${err}")
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "clang_format: sources differ from .clang-format (clang-format -i them):\n${bad}")
endif()
message(STATUS "clang_format: ${n} sources formatted as .clang-format says")
