# Simulation, in one room: the plant and its sensors, the disturbance
# configuration, the plant-coupled device models (RoboClaw lines, AMT20x,
# switches, magnets), the SITL board the firmware runs on, and the
# in-process simulated robot (the real fw::Firmware on the SITL board).
# htetro-fw-sim (fw_sim/) and the simavr harness (avr_sim/) are built here too.
add_library(htetro_sim STATIC
  src/rng.cpp
  src/plant.cpp
  src/sensors.cpp
  src/roboclaw_model.cpp
  src/plant_devices.cpp
  src/sitl_board.cpp
  src/sim_robot.cpp
  src/steering_calibration.cpp
  src/truth_publisher.cpp
  src/pty.cpp
)
target_include_directories(htetro_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# htetro_host_base: the RobotInterface SimRobot implements and the pose types.
target_link_libraries(htetro_sim PUBLIC htetro_host_base htetro::core htetro_fw_app Eigen3::Eigen util)  # util: openpty
target_compile_features(htetro_sim PUBLIC cxx_std_17)
target_link_libraries(htetro_sim PRIVATE htetro::warnings)

add_subdirectory(fw_sim)
add_subdirectory(avr_sim)  # skips itself when libsimavr is missing
