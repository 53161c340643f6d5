# Host tests: simulator parts, tracker, CLI, and the full course runs.
foreach(t rng course plant sensors tracker cli)
  htetro_test(test_host_${t} SOURCES test_${t}.cpp LIBS htetro::host)
  target_compile_features(test_host_${t} PRIVATE cxx_std_17)
endforeach()
htetro_test(test_host_course_runs SOURCES test_course_runs.cpp LIBS htetro::host)
target_compile_features(test_host_course_runs PRIVATE cxx_std_17)
