# Build-time checks and tools.

# AVR compile check of the core: every header of common/include/htetro is
# compiled for the ATmega2560 with the flags of the issue. Registered as a
# ctest so CI fails when the core stops compiling for AVR.
find_program(HTETRO_AVR_GXX avr-g++)
if(HTETRO_AVR_GXX)
  file(GLOB HTETRO_CORE_HEADERS ${PROJECT_SOURCE_DIR}/common/include/htetro/*.hpp)
  # "|"-separated: a ";"-list would be split into separate arguments.
  string(REPLACE ";" "|" HTETRO_CORE_HEADERS_LIST "${HTETRO_CORE_HEADERS}")
  add_test(NAME core_compiles_for_atmega2560
           COMMAND ${CMAKE_COMMAND}
                   -DAVR_GXX=${HTETRO_AVR_GXX}
                   -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/common/include
                   -DHEADERS=${HTETRO_CORE_HEADERS_LIST}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/avr_core_check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/avr_core_check.cmake)
else()
  message(WARNING "avr-g++ not found: the core's AVR compile check is skipped (run tools/install-deps.sh)")
endif()
