# Build-time checks and tools.

# AVR compile check of the core: every header of common/include/htetro is
# compiled for the ATmega2560 with the flags of the issue. Registered as a
# ctest so CI fails when the core stops compiling for AVR.
find_program(HTETRO_AVR_GXX avr-g++)

# htetro_avr_header_check(<test name> <header>...): a ctest that compiles each
# header alone and all of them together (with a float ModuleController main)
# for the ATmega2560 through avr_core_check.cmake. Used for the core here and
# for the link headers in tests/link.
function(htetro_avr_header_check name)
  if(NOT HTETRO_AVR_GXX)
    message(WARNING "avr-g++ not found: ${name} is skipped (run tools/install-deps.sh)")
    return()
  endif()
  # "|"-separated: a ";"-list would be split into separate arguments.
  string(REPLACE ";" "|" headers "${ARGN}")
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND}
                   -DAVR_GXX=${HTETRO_AVR_GXX}
                   -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/common/include
                   -DHEADERS=${headers}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -P ${PROJECT_SOURCE_DIR}/tools/avr_core_check.cmake)
endfunction()

file(GLOB HTETRO_CORE_HEADERS ${PROJECT_SOURCE_DIR}/common/include/htetro/*.hpp)
htetro_avr_header_check(core_compiles_for_atmega2560 ${HTETRO_CORE_HEADERS})
file(GLOB HTETRO_FIXED_HEADERS ${PROJECT_SOURCE_DIR}/common/include/htetro/fixed/*.hpp)
# The umbrella first: the check's link test instantiates the float controller too.
htetro_avr_header_check(fixed_core_compiles_for_atmega2560 ${PROJECT_SOURCE_DIR}/common/include/htetro/htetro.hpp
                        ${HTETRO_FIXED_HEADERS})

# htetro-demo: steering angles, radii and wheel rates of the seven shapes for
# one ICR given on the command line.
add_executable(htetro-demo demo/htetro_demo.cpp)
target_link_libraries(htetro-demo PRIVATE htetro::core)
target_link_libraries(htetro-demo PRIVATE htetro::warnings)
add_test(NAME demo_rejects_bad_arguments COMMAND htetro-demo 1.0 abc)
set_tests_properties(demo_rejects_bad_arguments PROPERTIES WILL_FAIL TRUE)
add_test(NAME demo_prints_seven_shapes COMMAND htetro-demo 0.0 2.0 0.2)
set_tests_properties(demo_prints_seven_shapes PROPERTIES
  PASS_REGULAR_EXPRESSION "shape J.*\n.*\n  1 .*\n  2 .*\n  3 .*\n  4 ")

# clang-tidy (.clang-tidy) over the core and link headers and the two ends of
# the link; bounded to a few translation units so it runs in seconds.
find_program(HTETRO_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
if(HTETRO_CLANG_TIDY)
  add_test(NAME clang_tidy
           COMMAND ${CMAKE_COMMAND} -DCLANG_TIDY=${HTETRO_CLANG_TIDY} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DBUILD_DIR=${CMAKE_BINARY_DIR} -P ${PROJECT_SOURCE_DIR}/tools/clang_tidy_check.cmake)
  set_tests_properties(clang_tidy PROPERTIES TIMEOUT 120)
else()
  message(WARNING "clang-tidy not found: ctest clang_tidy is skipped")
endif()

# clang-format (.clang-format) over every C++ source: a check, not a reformat.
find_program(HTETRO_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(HTETRO_CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${HTETRO_CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/tools/format_check.cmake)
  set_tests_properties(clang_format PROPERTIES TIMEOUT 120)
else()
  message(WARNING "clang-format not found: ctest clang_format is skipped")
endif()
