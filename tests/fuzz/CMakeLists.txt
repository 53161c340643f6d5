# Fuzzing the firmware's command handling: link frames through LinkServer +
# Firmware on the native test doubles, invariants on every main-loop pass
# (firmware_rig.hpp). The rig and its seeds are ordinary (g++) code, tested
# by fw_fuzz_rig_test; the fuzzer is built by clang++ inside the ctest
# (tests/link/run_fuzz.cmake), so the default build needs no clang flags.
set(HTETRO_FW_FUZZ_RIG ${CMAKE_CURRENT_SOURCE_DIR}/firmware_rig.cpp ${CMAKE_CURRENT_SOURCE_DIR}/firmware_seeds.cpp)
add_library(htetro_fw_fuzz_rig STATIC ${HTETRO_FW_FUZZ_RIG})
target_include_directories(htetro_fw_fuzz_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(htetro_fw_fuzz_rig PUBLIC htetro_test_doubles htetro_sim)
target_link_libraries(htetro_fw_fuzz_rig PRIVATE htetro::warnings)

htetro_test(fw_fuzz_rig_test SOURCES test_firmware_rig.cpp LIBS htetro_fw_fuzz_rig)
target_compile_definitions(fw_fuzz_rig_test PRIVATE HTETRO_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regressions")

add_executable(fw_fuzz_seeds write_firmware_seeds.cpp)
target_link_libraries(fw_fuzz_seeds PRIVATE htetro::warnings)
target_link_libraries(fw_fuzz_seeds PRIVATE htetro_fw_fuzz_rig)

set(HTETRO_FW_FUZZ_SECONDS 60 CACHE STRING "Seconds the firmware fuzzer runs in ctest (-max_total_time)")
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(HTETRO_LINK_CLANGXX ${CMAKE_CXX_COMPILER})
else()
  find_program(HTETRO_LINK_CLANGXX NAMES clang++ clang++-14)
endif()
if(HTETRO_LINK_CLANGXX)
  # Everything the fuzzer links, compiled by clang++ with the sanitizers: the
  # firmware application, the test doubles, the RoboClaw line model, the rig.
  get_target_property(_fw_sources htetro_fw_app SOURCES)
  list(TRANSFORM _fw_sources PREPEND ${PROJECT_SOURCE_DIR}/firmware/)
  set(_fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_firmware.cpp ${HTETRO_FW_FUZZ_RIG} ${_fw_sources}
      ${PROJECT_SOURCE_DIR}/tests/support/fake_hal.cpp ${PROJECT_SOURCE_DIR}/tests/support/fake_encoders.cpp
      ${PROJECT_SOURCE_DIR}/host/sim/src/roboclaw_model.cpp)
  set(_fuzz_includes ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/common/include ${PROJECT_SOURCE_DIR}/firmware
      ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/host/sim/include ${PROJECT_SOURCE_DIR}/host/base/include)
  # The library's own compile definitions (HTETRO_FW_ICR_PATH): the fuzzer
  # compiles its sources outside the target, so it passes them itself.
  get_target_property(_fuzz_defines htetro_fw_app INTERFACE_COMPILE_DEFINITIONS)
  string(REPLACE ";" "|" _fuzz_defines "${_fuzz_defines}")
  string(REPLACE ";" "|" _fuzz_sources "${_fuzz_sources}")
  string(REPLACE ";" "|" _fuzz_includes "${_fuzz_includes}")
  add_test(NAME fw_fuzz
           COMMAND ${CMAKE_COMMAND}
                   -DNAME=firmware
                   -DCLANGXX=${HTETRO_LINK_CLANGXX}
                   -DSOURCE=${_fuzz_sources}
                   -DINCLUDE_DIR=${_fuzz_includes}
                   -DDEFINES=${_fuzz_defines}
                   -DSTD=c++17
                   -DSEEDS_EXE=$<TARGET_FILE:fw_fuzz_seeds>
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
                   -DSECONDS=${HTETRO_FW_FUZZ_SECONDS}
                   -DMAX_LEN=4096
                   -P ${PROJECT_SOURCE_DIR}/tests/link/run_fuzz.cmake)
  math(EXPR _fw_fuzz_timeout "${HTETRO_FW_FUZZ_SECONDS} + 300")
  set_tests_properties(fw_fuzz PROPERTIES LABELS fuzz TIMEOUT ${_fw_fuzz_timeout})
else()
  message(WARNING "clang++ not found: the firmware fuzz test is skipped")
endif()
