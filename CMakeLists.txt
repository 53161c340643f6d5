cmake_minimum_required(VERSION 3.25)
project(htetro VERSION 0.1.0 LANGUAGES C CXX)

# One tree, two targets:
#  - the desktop build (default): core, host library and CLI, native firmware
#    application, tests; it also cross-builds the AVR firmware as a sub-build
#    when avr-gcc is installed (option HTETRO_BUILD_AVR);
#  - the AVR build (toolchain file cmake/avr-toolchain.cmake, preset "avr"):
#    only the firmware, for flashing.

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Strict warnings on the project's own code: every project target links
# htetro::warnings (PRIVATE), and htetro::warnings brings
# htetro::conversion_warnings with it: -Wconversion -Wsign-conversion
# -Wdouble-promotion for the native compilers on core, firmware, host
# libraries, CLIs and tests alike (third-party headers come in as system
# includes and are not checked). avr-gcc 5.4 reports every compound
# assignment to a uint8_t (x |= bit) under -Wconversion, so the AVR build
# keeps the base set; the same firmware sources get the full set in the
# native build.
add_library(htetro_warnings INTERFACE)
add_library(htetro::warnings ALIAS htetro_warnings)
target_compile_options(htetro_warnings INTERFACE -Wall -Wextra -Wshadow -Werror)
add_library(htetro_conversion_warnings INTERFACE)
add_library(htetro::conversion_warnings ALIAS htetro_conversion_warnings)
target_link_libraries(htetro_warnings INTERFACE htetro::conversion_warnings)
# The clang build (preset clang-asan) turns them off: they are the gcc build's
# check (clang's -Wconversion is a different, wider set), and with UBSan's
# shift and overflow instrumentation gcc itself reports expressions it
# accepts in the normal build (e.g. (w >> i) & 1u on a uint16_t).
option(HTETRO_CONVERSION_WARNINGS "-Wconversion -Wsign-conversion -Wdouble-promotion on htetro::conversion_warnings" ON)
if(HTETRO_CONVERSION_WARNINGS AND NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  target_compile_options(htetro_conversion_warnings INTERFACE -Wconversion -Wsign-conversion -Wdouble-promotion)
endif()

add_subdirectory(common)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  # Cross build for the ATmega2560: firmware only.
  add_subdirectory(firmware)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

option(HTETRO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HTETRO_BUILD_AVR "Cross-build the AVR firmware as a sub-build" ON)
option(HTETRO_SANITIZER_TESTS "ctest 'sanitizers': builds and runs the unit suites with clang under ASan+UBSan (preset clang-asan)" ON)

if(HTETRO_BUILD_TESTS)
  # Before any add_subdirectory, so every part can register ctests.
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(firmware)
add_subdirectory(host)
add_subdirectory(tools)

if(HTETRO_BUILD_TESTS)
  add_subdirectory(tests)
  if(HTETRO_SANITIZER_TESTS)
    # The README's test command runs the unit suites a second time, built by
    # clang under AddressSanitizer + UndefinedBehaviorSanitizer
    # (CMakePresets.json "clang-asan": build-clang-asan/, real-time suites
    # excluded): the tests under gcc (this build) and clang without a third
    # build. Labelled fuzz too, so the quick suite (ctest -LE fuzz) leaves it out.
    add_test(NAME sanitizers COMMAND ${CMAKE_COMMAND} --workflow --preset clang-asan
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(sanitizers PROPERTIES LABELS "fuzz;sanitize" TIMEOUT 1500 RUN_SERIAL ON)
  endif()
endif()
