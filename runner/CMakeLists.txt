file(GLOB TALUS_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(talus_runner STATIC ${TALUS_RUNNER_SOURCES})
target_include_directories(talus_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(talus_runner PUBLIC talus_core talus_io CLI11::CLI11)
