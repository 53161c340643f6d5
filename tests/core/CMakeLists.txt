# Core tests: one file per header, scenario-named cases.
set(core_tests params shape twist icr_locator module_targets concurrency forward_kinematics wheel_rates
    steering_transient icr_path_transient module_controller hinge_chain transform_plan hinge_move non_finite
    fixed_controller fixed_concurrency fixed_icr_path pose)
foreach(t ${core_tests})
  htetro_test(test_core_${t} SOURCES test_${t}.cpp LIBS htetro::core Eigen3::Eigen)
endforeach()
