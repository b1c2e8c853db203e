# tests of the report (issue 5)
set(TALUS_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(PNG REQUIRED)
find_package(EXPAT REQUIRED)

add_library(talus_reports_testlib STATIC fixture.cpp test_util.cpp)
target_include_directories(talus_reports_testlib PUBLIC ${TALUS_ROOT})
target_link_libraries(talus_reports_testlib PUBLIC nlohmann_json::nlohmann_json PNG::PNG EXPAT::EXPAT)
target_compile_definitions(talus_reports_testlib PUBLIC
  TALUS_REPORTS_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  TALUS_REPORTS_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")

foreach(t svg_plot_test report_test report_browser_test)
  add_executable(${t} ${t}.cc)
  target_link_libraries(${t} PRIVATE talus_reports talus_reports_testlib GTest::gtest_main)
  # the tests share fixture folders under out/: one at a time
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 RESOURCE_LOCK talus_reports_out)
endforeach()

# the findings verdict flips with the data (needs the lead's evaluator in runner/)
if(TARGET talus_runner AND EXISTS ${TALUS_ROOT}/runner/findings.h)
  add_executable(report_findings_flip_test report_findings_flip_test.cc)
  target_link_libraries(report_findings_flip_test PRIVATE talus_reports talus_runner talus_reports_testlib GTest::gtest_main)
  gtest_discover_tests(report_findings_flip_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 RESOURCE_LOCK talus_reports_out)
endif()
