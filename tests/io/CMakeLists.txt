# io/ tests: checked writes, JSON positions, CSV, SHA-256, staged runs (with SIGKILL), signals
add_executable(talus_io_tests
  files_test.cc json_doc_test.cc csv_test.cc staged_run_test.cc signals_test.cc run_folder_test.cc)
target_link_libraries(talus_io_tests PRIVATE talus_io GTest::gtest_main)
gtest_discover_tests(talus_io_tests TEST_PREFIX "io." DISCOVERY_TIMEOUT 60)
