# The real AVR firmware under simavr (host/sim/avr_sim, docs/avr_sim.md). Needs
# libsimavr (htetro_avr_sim) and the AVR firmware ELF (the native build's
# AVR sub-build, or -DHTETRO_AVR_SIM_FIRMWARE=...).
if(NOT TARGET htetro_avr_sim)
  message(STATUS "tests/avr: htetro-avr-sim not built (libsimavr missing): skipped")
  return()
endif()

htetro_test(avr_sim_test SOURCES test_avr_sim.cpp LIBS htetro_avr_sim)

# htetro-avr-sim --truth-port: the plant's pose over UDP (~2 s real time).
htetro_test(avr_truth_test SOURCES avr_truth_test.cpp LIBS htetro::host)
target_include_directories(avr_truth_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/sil)
target_compile_features(avr_truth_test PRIVATE cxx_std_17)
target_compile_definitions(avr_truth_test PRIVATE HTETRO_AVR_SIM_EXE="$<TARGET_FILE:htetro-avr-sim>"
                                                  HTETRO_AVR_SIM_FIRMWARE="${HTETRO_AVR_SIM_FIRMWARE}")
add_dependencies(avr_truth_test htetro-avr-sim)
if(TARGET htetro_fw_avr)
  add_dependencies(avr_truth_test htetro_fw_avr)
endif()

# The fixed-point tick on the AVR (the sub-build's fixed-core-vectors.elf)
# against the host build of the same vectors: bit-identical, per-mode cycles.
set(HTETRO_FIXED_VECTOR_CASES 500)
htetro_test(fixed_core_avr_test SOURCES test_fixed_core_avr.cpp LIBS htetro_avr_sim htetro::core)
get_filename_component(fw_avr_bin ${HTETRO_AVR_SIM_FIRMWARE} DIRECTORY)
target_compile_definitions(fixed_core_avr_test PRIVATE HTETRO_FIXED_VECTORS_ELF="${fw_avr_bin}/fixed-core-vectors.elf"
                                                       HTETRO_FIXED_VECTOR_CASES=${HTETRO_FIXED_VECTOR_CASES})
if(TARGET htetro_fw_avr)
  add_dependencies(fixed_core_avr_test htetro_fw_avr)
endif()
# The ICR path's fixed-point tick on the AVR (fixed-icr-vectors.elf) against
# the host build: bit-identical, cycles per shape and rule.
set(HTETRO_ICR_VECTOR_CASES 140)
htetro_test(fixed_icr_avr_test SOURCES test_fixed_icr_avr.cpp LIBS htetro_avr_sim htetro::core)
target_compile_definitions(fixed_icr_avr_test PRIVATE HTETRO_ICR_VECTORS_ELF="${fw_avr_bin}/fixed-icr-vectors.elf"
                                                      HTETRO_ICR_VECTOR_CASES=${HTETRO_ICR_VECTOR_CASES})
if(TARGET htetro_fw_avr)
  add_dependencies(fixed_icr_avr_test htetro_fw_avr)
endif()
target_compile_definitions(avr_sim_test PRIVATE HTETRO_AVR_SIM_FIRMWARE="${HTETRO_AVR_SIM_FIRMWARE}")
if(TARGET htetro_fw_avr)
  add_dependencies(avr_sim_test htetro_fw_avr)
endif()

# Whether the AVR binary completes the paper's course with odometry poses
# (what `htetro track` uses): ON since the firmware's stack scan became
# bounded and its RoboClaw queue stopped filling with stale requests (both
# had starved the cmd-78 encoder reads; docs/avr_sim.md). ON makes the bench
# and avr_track_course_* require the course.
set(HTETRO_AVR_COURSE_COMPLETES ON)  # since c57d0f8 (bounded stack scan, coalescing RoboClaw queue)

# `htetro-avr-sim --bench`: the JSON parses and its figures are consistent
# (real time, ~45 s; up to the 120 s course timeout when it does not complete).
add_test(NAME avr_sim_bench_json
         COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:htetro-avr-sim> -DELF=${HTETRO_AVR_SIM_FIRMWARE}
                 -DREQUIRE_COURSE=${HTETRO_AVR_COURSE_COMPLETES} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.cmake)
set_tests_properties(avr_sim_bench_json PROPERTIES TIMEOUT 200 RUN_SERIAL ON)

# The sub-build's image without the ICR-path mode (HTETRO_FW_ICR_PATH OFF, the
# default): `--bench --transient icr-path` exits 2 with one line saying the
# image lacks the mode and how to build one with it (a few seconds: refused
# right after the handshake).
if(NOT HTETRO_FW_ICR_PATH)
  add_test(NAME avr_icr_path_refused
           COMMAND sh -c "out=$(\"$0\" --bench --transient icr-path \"$1\" 2>&1 >/dev/null); rc=$?; echo \"$out\";
                          test $rc -eq 2 && test $(printf '%s\\n' \"$out\" | wc -l) -eq 1 &&
                          printf '%s' \"$out\" | grep -q 'built without the ICR-path mode.*-DHTETRO_FW_ICR_PATH=ON'"
                   $<TARGET_FILE:htetro-avr-sim> ${HTETRO_AVR_SIM_FIRMWARE})
  set_tests_properties(avr_icr_path_refused PROPERTIES TIMEOUT 60 RUN_SERIAL ON)
endif()

# The course with `htetro track` on the harness's pseudo-terminal, real time
# (~40 s each). RUN_SERIAL: real time; the harness drops (does not catch up)
# any lag behind the wall clock, so a loaded machine cannot stretch the
# host's keep-alive past the firmware's command watchdog (host/sim/avr_sim/pacing.hpp).
# Shapes O and S (the issue asks for O and one of S, T, Z; T and Z complete
# too by hand, ~40 s of real time each, kept out of ctest for time).
# O with ground truth: track reports the true error beside the estimate.
foreach(shape O S)
  set(truth "")
  if(shape STREQUAL "O")
    set(truth truth)
  endif()
  add_test(NAME avr_track_course_${shape}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/track_course.sh $<TARGET_FILE:htetro-avr-sim> $<TARGET_FILE:htetro>
                   ${HTETRO_AVR_SIM_FIRMWARE} ${shape} ${truth})
  set(disabled ON)
  if(HTETRO_AVR_COURSE_COMPLETES)
    set(disabled OFF)
  endif()
  set_tests_properties(avr_track_course_${shape} PROPERTIES TIMEOUT 180 RUN_SERIAL ON DISABLED ${disabled})
endforeach()

# The real .elf transforms O -> I under simavr and confirms the lock (issue 9).
add_test(NAME avr_shape_o_to_i
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shape_o_to_i.sh $<TARGET_FILE:htetro-avr-sim> $<TARGET_FILE:htetro>
                 ${HTETRO_AVR_SIM_FIRMWARE})
set_tests_properties(avr_shape_o_to_i PROPERTIES TIMEOUT 120 RUN_SERIAL ON
                     PASS_REGULAR_EXPRESSION "shape I latched: 1 moves in")
