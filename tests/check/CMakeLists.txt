# tests of the regression checker, `talus check` (check/README.md)
pkg_check_modules(TALUS_CHECK_TEST_AV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
add_executable(check_test check_test.cc video_writer.cc)
target_link_libraries(check_test PRIVATE talus_check talus_io GTest::gtest_main PkgConfig::TALUS_CHECK_TEST_AV)
target_compile_definitions(check_test PRIVATE TALUS_BINARY="${PROJECT_BINARY_DIR}/talus")
gtest_discover_tests(check_test DISCOVERY_TIMEOUT 60)

# the reduced experiment set against its committed baseline, and determinism of two runs
if(TARGET talus AND EXISTS ${PROJECT_SOURCE_DIR}/tests/baselines/regression/manifest.json)
  add_test(NAME check.regression_baseline
           COMMAND ${CMAKE_COMMAND} -DTALUS=$<TARGET_FILE:talus> -DSRC=${PROJECT_SOURCE_DIR}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regression-baseline -P ${CMAKE_CURRENT_SOURCE_DIR}/regression.cmake)
  add_test(NAME check.regression_determinism
           COMMAND ${CMAKE_COMMAND} -DTALUS=$<TARGET_FILE:talus> -DSRC=${PROJECT_SOURCE_DIR}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regression-determinism -DDETERMINISM=ON
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/regression.cmake)
  add_test(NAME check.damper_input_change
           COMMAND ${CMAKE_COMMAND} -DTALUS=$<TARGET_FILE:talus> -DSRC=${PROJECT_SOURCE_DIR}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/damper-input-change -P ${CMAKE_CURRENT_SOURCE_DIR}/damper.cmake)
  set_tests_properties(check.regression_baseline check.regression_determinism check.damper_input_change
                       PROPERTIES TIMEOUT 600 RUN_SERIAL ON)
endif()
