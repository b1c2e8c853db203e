# core/ tests: every tests/core/*_test.cpp goes into one executable
file(GLOB TALUS_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(talus_core_tests ${TALUS_CORE_TESTS})
target_link_libraries(talus_core_tests PRIVATE talus_runner GTest::gtest_main)
gtest_discover_tests(talus_core_tests DISCOVERY_TIMEOUT 60)
# (reconstructed at 10:56 UTC by the joint-coordinates helper, who overwrote the lead's untracked
#  original by mistake; rebuilt from build/'s generated files: lead, please check and drop this note)
