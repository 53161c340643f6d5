# htetro-fw-sim: the firmware application compiled natively, its devices
# simulated by the plant, the host link on a pseudo-terminal (build/bin/).
add_executable(htetro-fw-sim main.cpp pty_stream.cpp)
target_link_libraries(htetro-fw-sim PRIVATE htetro_sim util)
target_compile_features(htetro-fw-sim PRIVATE cxx_std_17)
target_link_libraries(htetro-fw-sim PRIVATE htetro::warnings)
