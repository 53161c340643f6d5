# Tracking: the course, the reference profile (trapezoid), the tracker and
# path followers, the runner, metrics, logs, plots, the configuration and the
# studies. Links base, link (the shape transformer reads link telemetry) and
# sim (the runner's in-process robot); nothing of the CLI.
add_library(htetro_host_tracking STATIC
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
  src/sweep.cpp
  src/transients_study.cpp
  src/reshape_study.cpp
  src/transform_log.cpp
  src/follower_study.cpp
  src/transformer.cpp
  src/config_file.cpp
  src/localisation_study.cpp
  src/localised_sim_robot.cpp
)
target_include_directories(htetro_host_tracking PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(htetro_host_tracking PUBLIC htetro_host_base htetro_host_link htetro_sim htetro::core
                      Eigen3::Eigen Threads::Threads)
target_compile_features(htetro_host_tracking PUBLIC cxx_std_17)
target_link_libraries(htetro_host_tracking PRIVATE htetro::warnings)
# Where `htetro` looks for tools/plot_*.py (overridable with HTETRO_TOOLS_DIR).
target_compile_definitions(htetro_host_tracking PRIVATE HTETRO_TOOLS_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/tools"
                                                        HTETRO_COURSES_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/courses")
find_package(tomlplusplus REQUIRED)  # Debian libtomlplusplus-dev (tools/install-deps.sh)
target_link_libraries(htetro_host_tracking PRIVATE tomlplusplus::tomlplusplus)
