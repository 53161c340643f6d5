# Plant-coupled firmware devices (RoboClaw lines, AMT20x SPI encoders,
# switches, magnets) for htetro-fw-sim and the simavr harness.
add_library(htetro_sim_devices STATIC src/plant_devices.cpp)
target_include_directories(htetro_sim_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(htetro_sim_devices PUBLIC htetro_host htetro_fw_fakes)
target_compile_features(htetro_sim_devices PUBLIC cxx_std_17)
target_compile_options(htetro_sim_devices PRIVATE ${HTETRO_WARNINGS})
