# The link: byte transports (serial port, pipes), the link client, the serial
# robot (RobotInterface over the link) and the pose inputs (UDP, estimator).
# Links base and the core only: nothing of tracking, the simulator or the CLI.
add_library(htetro_host_link STATIC
  src/byte_transport.cpp
  src/link_client.cpp
  src/pose_estimator.cpp
  src/pose_input.cpp
  src/serial_robot.cpp
  src/transient_mode_refusal.cpp
)
target_include_directories(htetro_host_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(htetro_host_link PUBLIC htetro_host_base htetro::core Threads::Threads)
target_compile_features(htetro_host_link PUBLIC cxx_std_17)
target_link_libraries(htetro_host_link PRIVATE htetro::warnings)
