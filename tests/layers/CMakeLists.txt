# The layer rules of docs/architecture.md, checked on the tree's #include
# lines, and the checker's own test (a planted violation of each rule caught).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME layer_rules COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                                    --root ${PROJECT_SOURCE_DIR})
  add_test(NAME layer_rules_checker_catches_violations
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.py
                   ${PROJECT_SOURCE_DIR}/tools/check_layers.py)
endif()
