# every tests/core/*_test.cpp goes into one executable, each TEST registered with ctest
file(GLOB TALUS_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(talus_core_tests ${TALUS_CORE_TESTS})
target_link_libraries(talus_core_tests PRIVATE talus_runner GTest::gtest_main)
target_compile_definitions(talus_core_tests PRIVATE TALUS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(talus_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
