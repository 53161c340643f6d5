# The header-only kinematics core. It compiles unchanged for the desktop and
# for the ATmega2560 (C++14, no standard-library headers, no heap).
add_library(htetro_core INTERFACE)
add_library(htetro::core ALIAS htetro_core)
target_include_directories(htetro_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(htetro_core INTERFACE cxx_std_14)
