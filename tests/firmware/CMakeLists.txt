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

# The firmware built without the ICR-path mode (HTETRO_FW_ICR_PATH = 0, the
# AVR image's default): its own copy of htetro_fw_app's sources and of the
# HAL fakes with the define 0 (the class layouts differ from the native
# library's, so nothing of htetro_fw_app may be linked), the RoboClaw line
# model from host/sim.
get_target_property(fw_sources htetro_fw_app SOURCES)
get_target_property(fw_dir htetro_fw_app SOURCE_DIR)
list(TRANSFORM fw_sources PREPEND ${fw_dir}/)
htetro_test(fw_without_icr_path_test
  SOURCES test_firmware_without_icr_path.cpp ${fw_sources}
          ${PROJECT_SOURCE_DIR}/tests/support/fake_hal.cpp ${PROJECT_SOURCE_DIR}/tests/support/fake_encoders.cpp
          ${PROJECT_SOURCE_DIR}/host/sim/src/roboclaw_model.cpp
  LIBS htetro_core)
target_include_directories(fw_without_icr_path_test PRIVATE ${fw_dir} ${PROJECT_SOURCE_DIR}/tests/support
                                                            ${PROJECT_SOURCE_DIR}/host/sim/include)
target_compile_definitions(fw_without_icr_path_test PRIVATE HTETRO_FW_ICR_PATH=0)
