# htetro-avr-sim: the real ATmega2560 firmware under simavr with byte/pin-level
# device models (docs/avr_sim.md). Added from host/sim/CMakeLists.txt only when
# libsimavr is found (Debian: simavr libsimavr-dev libelf-dev).
find_path(HTETRO_SIMAVR_INCLUDE simavr/sim_avr.h)
find_library(HTETRO_SIMAVR_LIB simavr)
find_library(HTETRO_ELF_LIB elf)
if(NOT HTETRO_SIMAVR_INCLUDE OR NOT HTETRO_SIMAVR_LIB OR NOT HTETRO_ELF_LIB)
  message(WARNING "libsimavr/libelf not found: htetro-avr-sim and the tests/avr suite are skipped (run tools/install-deps.sh)")
  set(HTETRO_AVR_SIM_AVAILABLE OFF CACHE INTERNAL "")
  return()
endif()
set(HTETRO_AVR_SIM_AVAILABLE ON CACHE INTERNAL "")
find_package(Threads REQUIRED)

add_library(htetro_avr_sim STATIC
  avr_sim.cpp
  budget.cpp
  bench.cpp
  pacing.cpp
)
target_include_directories(htetro_avr_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# simavr's headers are not warning-clean: -isystem.
target_include_directories(htetro_avr_sim SYSTEM PUBLIC ${HTETRO_SIMAVR_INCLUDE})
# The bench drives the tracker over the link (tracking, link); nothing of the CLI.
target_link_libraries(htetro_avr_sim PUBLIC htetro_host_tracking htetro_host_link htetro_sim ${HTETRO_SIMAVR_LIB} ${HTETRO_ELF_LIB}
                      Threads::Threads util)
target_compile_features(htetro_avr_sim PUBLIC cxx_std_17)
target_link_libraries(htetro_avr_sim PRIVATE htetro::warnings)

add_executable(htetro-avr-sim main.cpp)
target_link_libraries(htetro-avr-sim PRIVATE htetro_avr_sim)
target_link_libraries(htetro-avr-sim PRIVATE htetro::warnings)

# The firmware the tests and the bench run: the native build's AVR sub-build.
set(HTETRO_AVR_SIM_FIRMWARE ${CMAKE_BINARY_DIR}/firmware-avr/bin/htetro-fw.elf CACHE FILEPATH
    "AVR firmware ELF for the simavr tests")
