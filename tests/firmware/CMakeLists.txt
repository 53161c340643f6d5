# Firmware unit tests (issue 4): drivers and application on the native HAL fakes.
foreach(t crc16 roboclaw_packet roboclaw_engine amt20x as5048a calibration debouncer units shape_lock supervisor
          firmware_safety firmware_commands link_server)
  htetro_test(fw_${t}_test SOURCES ${t}_test.cpp LIBS htetro_fw_fakes)
endforeach()
