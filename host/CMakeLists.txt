# Host side: the waypoint tracker, the serial link and the `htetro` CLI; the
# simulation lives in sim/.
# C++17 (host only; the core stays C++14). Eigen is used by the plant's
# cross-check and the tests.
add_library(htetro_host
  src/course.cpp
  src/trapezoid.cpp
  src/tracker.cpp
  src/layer1_feedback.cpp
  src/path_follower.cpp
  src/continuous_follower.cpp
  src/metrics.cpp
  src/log_writer.cpp
  src/runner.cpp
  src/plotting.cpp
  src/cli.cpp
  src/experiment.cpp
  src/sweep.cpp
  src/transients_study.cpp
  src/reshape_study.cpp
  src/transform_log.cpp
  src/follower_study.cpp
  src/byte_transport.cpp
  src/link_client.cpp
  src/pose_estimator.cpp
  src/pose_input.cpp
  src/serial_robot.cpp
  src/link_cli.cpp
  src/plan_cli.cpp
  src/transformer.cpp
  src/number_parse.cpp
  src/config_file.cpp
  src/param_cli.cpp
)
add_library(htetro::host ALIAS htetro_host)
target_include_directories(htetro_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(htetro_host PUBLIC htetro::core htetro_sim Eigen3::Eigen)
target_compile_features(htetro_host PUBLIC cxx_std_17)
target_link_libraries(htetro_host PRIVATE htetro::warnings)
# Where `htetro` looks for tools/plot_*.py (overridable with HTETRO_TOOLS_DIR).
target_compile_definitions(htetro_host PRIVATE HTETRO_TOOLS_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/tools"
                                               HTETRO_COURSES_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/courses")
find_package(tomlplusplus REQUIRED)  # Debian libtomlplusplus-dev (tools/install-deps.sh)
target_link_libraries(htetro_host PRIVATE tomlplusplus::tomlplusplus)
find_package(Threads REQUIRED)
target_link_libraries(htetro_host PUBLIC Threads::Threads)

add_executable(htetro app/main.cpp)
target_link_libraries(htetro PRIVATE htetro_host)
target_compile_features(htetro PRIVATE cxx_std_17)
target_link_libraries(htetro PRIVATE htetro::warnings)

# Simulation: plant, device models, SITL board, htetro-fw-sim, htetro-avr-sim.
add_subdirectory(sim)
