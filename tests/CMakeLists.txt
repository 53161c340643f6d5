# GoogleTest suites, one folder per part of the tree. Each folder is added
# only when it exists, so parts can land one at a time.
function(htetro_test name)
  # htetro_test(<name> SOURCES ... LIBS ...): one executable, tests discovered.
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE htetro::warnings)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Scripted test doubles of the firmware's HAL (clock, ticks, byte streams,
# SPI, switches, magnets, EEPROM, encoders): tests only. The device models a
# product uses (the RoboClaw line, the plant-coupled devices) are the
# simulator's (host/sim).
add_library(htetro_test_doubles STATIC support/fake_hal.cpp support/fake_encoders.cpp)
target_include_directories(htetro_test_doubles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(htetro_test_doubles PUBLIC htetro_fw_app)
target_link_libraries(htetro_test_doubles PRIVATE htetro::warnings)

foreach(part core firmware host link avr sil fuzz layers cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
