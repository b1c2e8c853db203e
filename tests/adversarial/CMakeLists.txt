add_executable(talus_adversarial_tests adversarial_test.cpp)
target_link_libraries(talus_adversarial_tests PRIVATE talus_io GTest::gtest_main)
target_compile_definitions(talus_adversarial_tests PRIVATE TALUS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           TALUS_BINARY="$<TARGET_FILE:talus>")
target_include_directories(talus_adversarial_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(talus_adversarial_tests talus)
# one ctest test for the whole corpus: its rows share the previous run and shards that the suite
# sets up once (about a minute on 2 cores); a failure names its row (Corpus/Adversarial.Row/<row>)
add_test(NAME adversarial_corpus COMMAND talus_adversarial_tests)
set_tests_properties(adversarial_corpus PROPERTIES TIMEOUT 900 LABELS adversarial)
