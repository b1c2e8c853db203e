file(GLOB TALUS_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(talus_io STATIC ${TALUS_IO_SOURCES})
target_include_directories(talus_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(talus_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog OpenSSL::Crypto CLI11::CLI11)
