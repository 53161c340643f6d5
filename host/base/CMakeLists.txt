# The host's shared vocabulary: the pose types, the abstract robot every room
# drives or implements, the exit status of every command, and the one strict
# number rule with the command-line parser (CLI11). Depends on the core only.
add_library(htetro_host_base STATIC
  src/command_line.cpp
  src/mask_text.cpp
  src/number_parse.cpp
  src/robot_stop.cpp
  src/transient_mode.cpp
)
target_include_directories(htetro_host_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(CLI11 CONFIG REQUIRED)  # Debian libcli11-dev (tools/install-deps.sh)
target_link_libraries(htetro_host_base PUBLIC htetro::core CLI11::CLI11)
target_compile_features(htetro_host_base PUBLIC cxx_std_17)
target_link_libraries(htetro_host_base PRIVATE htetro::warnings)
