# The real AVR firmware under simavr (tools/avr_sim, docs/avr_sim.md). Needs
# libsimavr (htetro_avr_sim) and the AVR firmware ELF (the native build's
# AVR sub-build, or -DHTETRO_AVR_SIM_FIRMWARE=...).
if(NOT TARGET htetro_avr_sim)
  message(STATUS "tests/avr: htetro-avr-sim not built (libsimavr missing): skipped")
  return()
endif()

htetro_test(avr_sim_test SOURCES avr_sim_test.cpp LIBS htetro_avr_sim)
target_compile_definitions(avr_sim_test PRIVATE HTETRO_AVR_SIM_FIRMWARE="${HTETRO_AVR_SIM_FIRMWARE}")
if(TARGET htetro_fw_avr)
  add_dependencies(avr_sim_test htetro_fw_avr)
endif()

# `htetro-avr-sim --bench`: the JSON parses and its figures are consistent.
add_test(NAME avr_sim_bench_json
         COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:htetro-avr-sim> -DELF=${HTETRO_AVR_SIM_FIRMWARE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.cmake)
set_tests_properties(avr_sim_bench_json PROPERTIES TIMEOUT 120)

# The course with `htetro track` on the harness's pseudo-terminal, real time
# (~45 s each). DISABLED until the real-time pacing keeps up on the shared
# CI cores (docs/avr_sim.md, "Known gaps"); run with ctest -R avr_track --include-disabled... or the script.
foreach(shape O Z)
  add_test(NAME avr_track_course_${shape}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/track_course.sh $<TARGET_FILE:htetro-avr-sim> $<TARGET_FILE:htetro>
                   ${HTETRO_AVR_SIM_FIRMWARE} ${shape})
  set_tests_properties(avr_track_course_${shape} PROPERTIES TIMEOUT 150 RUN_SERIAL ON DISABLED ON)
endforeach()
