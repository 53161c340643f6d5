# The link protocol (common/include/htetro/link): unit tests, the AVR compile
# check of its headers, and the libFuzzer run.

htetro_test(link_tests
  SOURCES test_crc16.cpp test_frame_encoder.cpp test_frame_decoder.cpp test_commands.cpp
          test_replies.cpp test_telemetry.cpp test_parse.cpp test_param_table.cpp test_sequence.cpp
          test_vocabulary.cpp
  LIBS htetro::core)

# --- AVR: every link header compiles for the ATmega2560 ---------------------
# The check's link step also builds a main() that uses the core, so the core's
# umbrella header goes first (htetro_avr_header_check: tools/CMakeLists.txt).
file(GLOB HTETRO_LINK_HEADERS ${PROJECT_SOURCE_DIR}/common/include/htetro/link/*.hpp)
htetro_avr_header_check(link_compiles_for_atmega2560 ${PROJECT_SOURCE_DIR}/common/include/htetro/htetro.hpp
                        ${HTETRO_LINK_HEADERS})
find_program(HTETRO_LINK_AVR_GXX avr-g++)
if(HTETRO_LINK_AVR_GXX)
  # Size of a firmware-side use of the link (decode + parse + telemetry + NACK).
  add_test(NAME link_avr_footprint
           COMMAND ${CMAKE_COMMAND}
                   -DAVR_GXX=${HTETRO_LINK_AVR_GXX}
                   -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/common/include
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/avr_link_footprint.cpp
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/avr_link_footprint
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/avr_footprint.cmake)
else()
  message(WARNING "avr-g++ not found: the link's AVR footprint check is skipped")
endif()

# --- fuzzing ----------------------------------------------------------------
# The seed generator is an ordinary (g++) program; the fuzzer itself is built
# by clang++ inside the ctest, so the default g++ build needs no clang flags.
add_executable(link_fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(link_fuzz_seeds PRIVATE htetro::warnings)
target_link_libraries(link_fuzz_seeds PRIVATE htetro::core)

set(HTETRO_FUZZ_SECONDS 60 CACHE STRING "Seconds the link fuzzer runs in ctest (-max_total_time)")
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(HTETRO_LINK_CLANGXX ${CMAKE_CXX_COMPILER})
  # A clang build also gets the fuzzer as a regular target, for local runs.
  add_executable(link_fuzzer fuzz_link.cpp)
  target_link_libraries(link_fuzzer PRIVATE htetro::warnings)
  target_compile_options(link_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(link_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(link_fuzzer PRIVATE htetro::core)
else()
  find_program(HTETRO_LINK_CLANGXX NAMES clang++ clang++-14)
endif()
if(HTETRO_LINK_CLANGXX)
  add_test(NAME link_fuzz
           COMMAND ${CMAKE_COMMAND}
                   -DCLANGXX=${HTETRO_LINK_CLANGXX}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/fuzz_link.cpp
                   -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/common/include
                   -DSEEDS_EXE=$<TARGET_FILE:link_fuzz_seeds>
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
                   -DSECONDS=${HTETRO_FUZZ_SECONDS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  math(EXPR _fuzz_timeout "${HTETRO_FUZZ_SECONDS} + 180")
  set_tests_properties(link_fuzz PROPERTIES LABELS fuzz TIMEOUT ${_fuzz_timeout})
else()
  message(WARNING "clang++ not found: the link fuzz test is skipped")
endif()
