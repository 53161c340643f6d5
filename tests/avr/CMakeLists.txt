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
