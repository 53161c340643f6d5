# Host side, in rooms by concern (docs/architecture.md gives the layer rules,
# checked by the ctest host_layer_rules). Each room is a library with its own
# include dir, all exposing "htetro_host/<name>.hpp"; a room links only the
# rooms below it:
#   base     - the shared vocabulary: pose, RobotInterface, exit status, strict numbers
#   sim/     - plant, device models, SITL board, SimRobot, htetro-fw-sim, htetro-avr-sim
#   link     - transports, link client, serial robot, pose input and estimator
#   tracking - reference profile, tracker, path followers, runner, metrics, logs, studies
#   cli      - the `htetro` commands, one file a command, and their dispatch
# C++17 (host only; the core stays C++14).
find_package(Threads REQUIRED)

add_subdirectory(base)
# Simulation: plant, device models, SITL board, SimRobot, the pty, htetro-fw-sim and
# htetro-avr-sim (whose bench drives the tracker over the link).
add_subdirectory(sim)
add_subdirectory(link)
add_subdirectory(tracking)
add_subdirectory(cli)

# Every host room, for the tests.
add_library(htetro_host INTERFACE)
add_library(htetro::host ALIAS htetro_host)
target_link_libraries(htetro_host INTERFACE htetro_host_cli htetro_host_tracking htetro_host_link htetro_host_base)

add_executable(htetro app/main.cpp)
target_link_libraries(htetro PRIVATE htetro_host_cli)
target_compile_features(htetro PRIVATE cxx_std_17)
target_link_libraries(htetro PRIVATE htetro::warnings)
