# Host tests: simulator parts, tracker, CLI, and the full course runs.
foreach(t rng course plant plant_hinges sensors disturbances tracker cli plan_cli stale_pose pose_input pose_estimator config_file
        transformations transform_faults transient_mode transient_mode_refusal reshape_study localised_sim_robot base_helpers sim_telemetry)
  htetro_test(test_host_${t} SOURCES test_${t}.cpp LIBS htetro::host)
  target_compile_features(test_host_${t} PRIVATE cxx_std_17)
endforeach()
htetro_test(test_host_course_runs SOURCES test_course_runs.cpp LIBS htetro::host)
target_compile_features(test_host_course_runs PRIVATE cxx_std_17)

# `htetro plan` end to end: the steps and cost of J -> T, exit 2 on a bad shape.
add_test(NAME host_plan_prints_steps_and_cost COMMAND htetro plan J T)
set_tests_properties(host_plan_prints_steps_and_cost PROPERTIES
  PASS_REGULAR_EXPRESSION "step  hinge[^\n]*\n1 [^\n]*\n2 [^\n]*\n3 [^\n]*\ncost: 360 deg swept, 3 moves")
add_test(NAME host_plan_unknown_shape_exits_2
         COMMAND sh -c "\"$0\" plan I X; test $? -eq 2" $<TARGET_FILE:htetro>)

# The CLI end to end: a PNG from `htetro sim --plot` (needs python3-matplotlib).
if(EXISTS /usr/bin/python3)
  add_test(NAME host_sim_writes_plot
           COMMAND sh -c "rm -f \"$1\" && \"$0\" sim --quiet --shape T --plot \"$1\" && test -s \"$1\""
                   $<TARGET_FILE:htetro> ${CMAKE_CURRENT_BINARY_DIR}/sim_T.png)
  # `htetro experiment --reshape --plot-dir`: the study's map and two transformation figures.
  add_test(NAME host_reshape_writes_plots
           COMMAND sh -c "rm -rf \"$1\" && \"$0\" experiment --reshape --out \"$1\" --plot-dir \"$1\" && test -s \"$1/reshape.png\" && test -s \"$1/transform_O_I.png\" && test -s \"$1/transform_I_T.png\""
                   $<TARGET_FILE:htetro> ${CMAKE_CURRENT_BINARY_DIR}/reshape)
  # A run with a transformation also writes the transformation figure.
  add_test(NAME host_sim_reshape_writes_transform_plot
           COMMAND sh -c "rm -f \"$1\" \"$2\" && \"$0\" sim --quiet --shape O --reshape I --plot \"$1\" && test -s \"$1\" && test -s \"$2\""
                   $<TARGET_FILE:htetro> ${CMAKE_CURRENT_BINARY_DIR}/reshape_O_I.png ${CMAKE_CURRENT_BINARY_DIR}/reshape_O_I_transform.png)
  add_test(NAME host_sim_bad_course_exits_2
           COMMAND sh -c "\"$0\" sim --quiet --course /nonexistent.csv; test $? -eq 2" $<TARGET_FILE:htetro>)
endif()

# The continuous follower on the paper's course and courses/*.csv, every shape.
htetro_test(test_host_continuous_follower SOURCES test_continuous_follower.cpp LIBS htetro::host)
target_compile_features(test_host_continuous_follower PRIVATE cxx_std_17)
target_compile_definitions(test_host_continuous_follower PRIVATE HTETRO_COURSES_DIR="${PROJECT_SOURCE_DIR}/courses")
# --follower: a bad name is bad input (exit 2) on sim, experiment and track.
add_test(NAME host_follower_bad_name_exits_2
         COMMAND sh -c "for c in sim experiment track; do \"$0\" $c --follower pure-pursuit >/dev/null 2>&1; test $? -eq 2 || exit 1; done" $<TARGET_FILE:htetro>)
