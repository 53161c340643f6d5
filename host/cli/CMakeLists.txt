# The `htetro` command line: one file a command and the dispatch (cli.cpp).
# The top room: links tracking, link, sim and base; nothing links it but the
# `htetro` executable and the tests.
add_library(htetro_host_cli STATIC
  src/cli.cpp
  src/command_helpers.cpp
  src/course_run_options.cpp
  src/link_cli_util.cpp
  src/stop_signal.cpp
  src/sim_cli.cpp
  src/sil_cli.cpp
  src/track_cli.cpp
  src/monitor_cli.cpp
  src/lock_cli.cpp
  src/config_cli.cpp
  src/experiment.cpp
  src/plan_cli.cpp
  src/param_cli.cpp
)
target_include_directories(htetro_host_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(htetro_host_cli PUBLIC htetro_host_tracking htetro_host_link htetro_host_base htetro_sim
                      htetro::core)
target_compile_features(htetro_host_cli PUBLIC cxx_std_17)
target_link_libraries(htetro_host_cli PRIVATE htetro::warnings)
