# Firmware unit tests: drivers and application against the scripted HAL test
# doubles (tests/support). The application-level suites drive the firmware
# against the simulator's RoboClaw line model (host/sim), the one model of a
# RoboClaw unit in the project.
foreach(t crc16 roboclaw_packet roboclaw_engine amt20x as5048a calibration debouncer units shape_lock supervisor hinge_mover
        core_controller)
  htetro_test(fw_${t}_test SOURCES test_${t}.cpp LIBS htetro_test_doubles)
endforeach()
foreach(t firmware_safety firmware_commands firmware_params link_server core_icr_path)
  htetro_test(fw_${t}_test SOURCES test_${t}.cpp LIBS htetro_test_doubles htetro_sim)
endforeach()
