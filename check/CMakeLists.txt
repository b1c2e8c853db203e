# the regression checker, `talus check` (check/README.md)
pkg_check_modules(TALUS_CHECK_DEPS REQUIRED IMPORTED_TARGET libpng libavformat libavcodec libavutil libswscale)
file(GLOB TALUS_CHECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(talus_check STATIC ${TALUS_CHECK_SOURCES})
target_include_directories(talus_check PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(talus_check PUBLIC talus_io CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::TALUS_CHECK_DEPS)
