# Software in the loop through a pseudo-terminal: htetro-fw-sim against the
# link client and `htetro track`. Each test starts its own fw-sim (openpty
# gives each a unique device), so they run in parallel.
htetro_test(test_sil_link SOURCES test_sil_link.cpp LIBS htetro::host)
target_compile_features(test_sil_link PRIVATE cxx_std_17)
target_compile_definitions(test_sil_link PRIVATE HTETRO_FW_SIM_EXE="$<TARGET_FILE:htetro-fw-sim>")
add_dependencies(test_sil_link htetro-fw-sim)

# The paper's course end to end through the pty, in real time (~40 s).
add_test(NAME sil_course_through_pty COMMAND htetro sim --sil --quiet --timeout 120)
# Real time: run alone so a loaded machine does not starve the 250 ms link timeouts.
set_tests_properties(sil_course_through_pty PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "completed in")
# The same with the continuous follower (~30 s real time): done in 20-29 s,
# which only the continuous follower does (the segment tracker: ~38.6 s);
# and a bad follower name refused before the simulator starts (exit 2, one
# line naming it).
add_test(NAME sil_course_continuous_through_pty COMMAND htetro sim --sil --quiet --timeout 120 --follower continuous)
set_tests_properties(sil_course_continuous_through_pty PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
                     PASS_REGULAR_EXPRESSION "completed in 2[0-9][.]")
add_test(NAME sil_follower_bad_name_exits_2
         COMMAND sh -c "m=$(\"$0\" sim --sil --follower pure-pursuit 2>&1 >/dev/null); test $? -eq 2 && test \"$m\" = 'htetro sim --sil: --follower needs segments or continuous'" $<TARGET_FILE:htetro>)

# The plant-coupled device layer (host/sim): fault-injection hooks, encoder convention.
htetro_test(test_plant_devices SOURCES test_plant_devices.cpp LIBS htetro_sim)

# Signals, latched faults, UDP pose validation, pty exclusivity (real time, ~25 s).
htetro_test(test_sil_safety SOURCES test_sil_safety.cpp LIBS htetro::host)
target_compile_features(test_sil_safety PRIVATE cxx_std_17)
target_compile_definitions(test_sil_safety PRIVATE HTETRO_FW_SIM_EXE="$<TARGET_FILE:htetro-fw-sim>"
                                                   HTETRO_EXE="$<TARGET_FILE:htetro>")
add_dependencies(test_sil_safety htetro-fw-sim htetro)
# The simulated RoboClaw units behave like real ones (host/sim/roboclaw_model, docs/hardware.md).
htetro_test(test_roboclaw_model SOURCES test_roboclaw_model.cpp LIBS htetro_sim)
# The firmware on the SITL board against a robot whose RoboClaw units are wired at other addresses.
htetro_test(test_miswired_roboclaw SOURCES test_miswired_roboclaw.cpp LIBS htetro_sim)
# One firmware: the command-interface path of `htetro sim` and the LinkServer
# path of htetro-fw-sim send the same wheel commands tick by tick.
htetro_test(test_one_firmware SOURCES test_one_firmware.cpp LIBS htetro_sim)
target_compile_features(test_one_firmware PRIVATE cxx_std_17)
# Ground truth over UDP (--truth-port) from htetro-fw-sim (~1 s real time).
htetro_test(test_sil_truth SOURCES test_sil_truth.cpp LIBS htetro::host htetro_sim)
target_compile_features(test_sil_truth PRIVATE cxx_std_17)
target_compile_definitions(test_sil_truth PRIVATE HTETRO_FW_SIM_EXE="$<TARGET_FILE:htetro-fw-sim>")
add_dependencies(test_sil_truth htetro-fw-sim)
target_compile_features(test_sil_truth PRIVATE cxx_std_17)
