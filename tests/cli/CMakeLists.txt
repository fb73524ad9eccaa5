# Runs the sixpack executable as a user would.
add_executable(cli_tests cli_test.cpp hostile_input_test.cpp cli_testing.cpp)
target_link_libraries(cli_tests PRIVATE sixpack_core GTest::gtest GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE SIXPACK_EXE="$<TARGET_FILE:sixpack>")
add_dependencies(cli_tests sixpack)
gtest_discover_tests(cli_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
