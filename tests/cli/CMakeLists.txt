# Command lines end to end (CLI11): --help lists every option with its unit or
# default, and every numeric option refuses bad numbers (5x, 80abc, hex, ...)
# with exit 2 and one line naming the option.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  return()
endif()
set(CHECK_CLI ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.py)

add_test(NAME cli_fw_sim_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro-fw-sim>
                 --help-has --shape=O --help-has --ideal=disturbances --help-has --seed==1
                 --help-has --start=[m] --help-has --start==0,0,0 --help-has --protocol=default
                 --help-has --cut-link-after=[s] --help-has --duration=[s] --help-has --truth-port=[rad]
                 --numeric --seed --numeric --protocol --numeric --cut-link-after --numeric --duration
                 --numeric --truth-port --numeric --start)
if(TARGET htetro-avr-sim)
  add_test(NAME cli_avr_sim_help_and_numbers
           COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro-avr-sim> --arg none.elf
                   --help-has FIRMWARE.elf=REQUIRED --help-has --bench=JSON --help-has --shape==O
                   --help-has --ideal=disturbances --help-has --seconds=[s] --help-has --seconds==0
                   --numeric --seconds)
endif()

# `htetro` commands by CLI11.
add_test(NAME cli_htetro_config_help
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg config
                 --help-has --profile==default --help-has --profile=hardware --help-has --ideal=ideal
                 --help-has --config=FILE)
add_test(NAME cli_htetro_monitor_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg monitor
                 --help-has --port=DEV --help-has --baud==115200 --help-has --baud=[baud] --help-has --duration=[s]
                 --numeric --duration --numeric --baud)
add_test(NAME cli_htetro_shape_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg shape --arg O
                 --help-has SHAPE=REQUIRED --help-has SHAPE=I|L|Z|O|T|S|J --help-has --baud==115200 --numeric --baud)
foreach(cmd unlock clear-faults)
  add_test(NAME cli_htetro_${cmd}_help_and_numbers
           COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg ${cmd}
                   --help-has --port=DEV --help-has --baud=[baud] --numeric --baud)
endforeach()
add_test(NAME cli_htetro_param_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg param --arg steer_kp
                 --help-has --baud==115200 --help-has "NAME VALUE=unit" --numeric --baud)
# A lenient VALUE (hex, trailing letters, inf) is refused before any port is opened.
foreach(v 0x10 5x inf)
  add_test(NAME cli_htetro_param_value_${v}_exits_2
           COMMAND sh -c "\"$0\" param steer_kp $1 2>&1 | grep -q \"steer_kp: '$1' is not a number\" && \"$0\" param steer_kp $1; test $? -eq 2"
                   $<TARGET_FILE:htetro> ${v})
endforeach()
add_test(NAME cli_htetro_param_missing_port_exits_2
         COMMAND sh -c "\"$0\" param 2>&1 | grep -q 'htetro param: --port DEV is required' && \"$0\" param; test $? -eq 2"
                 $<TARGET_FILE:htetro>)
add_test(NAME cli_htetro_plan_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg plan --arg I --arg O
                 --help-has "FROM=I L Z O T S J" --help-has TO=SHAPE --help-has --table=42
                 --help-has "--clearance==0.008" --help-has "--clearance=[fraction of the block side l]"
                 --help-has --unlatched-rests=latched --numeric --clearance)
add_test(NAME cli_htetro_plan_missing_shapes_exits_2
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg plan --arg I --missing TO)
add_test(NAME cli_htetro_experiment_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg experiment
                 --help-has --out==experiment --help-has --seed=sim.seed --help-has --jobs==2
                 --help-has "--jobs=INTEGER in [1 .. 64]" --help-has --profile==default --help-has --config=FILE
                 --help-has --transient=lambda|icr-path --help-has --transients-per-shape==1000
                 --help-has --follower=[segments|continuous] --help-has --follower=study
                 --help-has --localisation-runs==5 --help-has --plot-dir=DIR --help-has --sweep=hardware
                 --numeric --seed --numeric --jobs --numeric --transients-per-shape --numeric --localisation-runs)
add_test(NAME cli_htetro_sim_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg sim --arg --quiet
                 --help-has --shape==O --help-has --shape=I|L|Z|O|T|S|J --help-has --reshape=I|L|Z|O|T|S|J
                 --help-has --course=[m] --help-has --start==0,0,0 --help-has --start=[deg]
                 --help-has --log=FILE --help-has --plot=PNG --help-has --seed=sim.seed
                 --help-has --timeout==300 --help-has --timeout=[s] --help-has --quiet=progress
                 --help-has --profile==default --help-has --ideal=noise --help-has --config=wins
                 --help-has --transient=robot.transient_mode --help-has --follower=tracker.follower
                 --help-has --sil=--help
                 --numeric --seed --numeric --timeout --numeric --start)
add_test(NAME cli_htetro_track_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg track
                 --help-has --port=DEV --help-has --baud==115200 --help-has --baud=[baud]
                 --help-has --shape==O --help-has --course=FILE --help-has --start=[m] --help-has --log=FILE
                 --help-has --timeout==300 --help-has --timeout=[s] --help-has --pose==odom
                 --help-has --pose=raw:udp:PORT --help-has --odom-std=0.02,1.15 --help-has --odom-std=[deg]
                 --help-has --pose-std=0.03,1.15 --help-has --config=[fusion] --help-has --truth=udp:PORT
                 --help-has --pose-timeout==0.5 --help-has --pose-timeout=[s] --help-has --pose-bind==127.0.0.1
                 --help-has --pose-sender=ADDR:PORT --help-has --clear-faults=faults
                 --help-has --transient=transient_mode --help-has "--follower=default: segments"
                 --numeric --baud --numeric --timeout --numeric --pose-timeout --numeric --start
                 --numeric --odom-std --numeric --pose-std --numeric --pose --numeric --truth
                 --missing --port)
# `htetro sim --sil`: every check is done before htetro-fw-sim is started.
add_test(NAME cli_htetro_sim_sil_help_and_numbers
         COMMAND Python3::Interpreter ${CHECK_CLI} $<TARGET_FILE:htetro> --arg sim --arg --sil
                 --help-has --sil=htetro-fw-sim --help-has --ideal=disturbances --help-has "--seed=(1)"
                 --help-has --shape==O --help-has --timeout==300 --help-has --timeout=[s] --help-has --course=FILE
                 --help-has --log=FILE --help-has --pose==odom --help-has "--follower=default: segments"
                 --help-has --pose-timeout=[s] --help-has --clear-faults=faults
                 --numeric --seed --numeric --timeout --numeric --pose-timeout --numeric --start --numeric --pose)
# The command line wins over --config: the file's seed, follower and transients
# apply only where the options are not given.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/precedence.toml "[sim]\nseed = 5\n[tracker]\nfollower = 1\n[robot]\ntransient_mode = 1\n")
add_test(NAME cli_htetro_sim_command_line_wins_over_config
         COMMAND sh -c "
           a=$(\"$0\" sim --quiet --timeout 0.1 --config \"$1\" | head -n 1)
           b=$(\"$0\" sim --quiet --timeout 0.1 --config \"$1\" --seed 7 --follower segments --transient lambda | head -n 1)
           test \"$a\" = \"disturbed simulation, seed 5, config $1, transients icr-path, follower continuous\" &&
           test \"$b\" = \"disturbed simulation, seed 7, config $1, transients lambda, follower segments\""
                 $<TARGET_FILE:htetro> ${CMAKE_CURRENT_BINARY_DIR}/precedence.toml)
