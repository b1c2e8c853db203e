add_executable(talus_adversarial_tests adversarial_test.cpp)
target_link_libraries(talus_adversarial_tests PRIVATE talus_io GTest::gtest_main)
target_compile_definitions(talus_adversarial_tests PRIVATE TALUS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           TALUS_BINARY="$<TARGET_FILE:talus>")
target_include_directories(talus_adversarial_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(talus_adversarial_tests talus)
gtest_discover_tests(talus_adversarial_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS adversarial)
