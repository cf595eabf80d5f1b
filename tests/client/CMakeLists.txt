# planet::client: cache, drawn cuts, flights, and against an in-process planet-server on port 0
# (both transports, priorities, cancels, HTTP fallback); the planet-client binary end to end.
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(client_tests
  cache_test.cc
  client_test.cc
  demo_test.cc
  drawable_cut_test.cc
  flight_test.cc
  queries_test.cc
  transport_core_test.cc
  transport_test.cc
  wrong_tile_test.cc
)
# The server's and the client's internal headers (server/src; client/src/transport_core.h).
target_include_directories(client_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/server
                           ${PROJECT_SOURCE_DIR}/server/src ${PROJECT_SOURCE_DIR}/client/src)
target_link_libraries(client_tests PRIVATE planet::client planet::server planet::proto
                      Boost::headers spdlog::spdlog ZLIB::ZLIB nlohmann_json::nlohmann_json
                      GTest::gtest_main planet_warnings)
target_compile_definitions(client_tests PRIVATE
                           PLANET_CLIENT_BINARY="$<TARGET_FILE:planet-client>")
add_dependencies(client_tests planet-client)
gtest_discover_tests(client_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS client)
