# planet::server over real sockets (and the planet-server binary for the shutdown tests).
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_executable(server_tests
  api_test.cc
  cache_test.cc
  detail_params_test.cc
  congestion_control_test.cc
  connection_slots_test.cc
  errors_test.cc
  heights_body_test.cc
  hit_path_test.cc
  http_conformance_test.cc
  file_write_test.cc
  http_semantics_test.cc
  limits_test.cc
  query_test.cc
  log_test.cc
  reply_headers_test.cc
  request_test.cc
  send_memory_test.cc
  shutdown_test.cc
  simple_request_test.cc
  slow_clients_test.cc
  splice_pipes_test.cc
  static_test.cc
  stream_protocol_test.cc
  stream_scheduler_test.cc
  stream_test.cc
  tile_cache_test.cc
  tileset_route_test.cc
)
target_include_directories(server_tests PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(server_tests PRIVATE planet::server planet::proto planet::generator
                      Boost::headers spdlog::spdlog ZLIB::ZLIB nlohmann_json::nlohmann_json
                      Threads::Threads GTest::gtest_main planet_warnings)
target_compile_definitions(server_tests PRIVATE
                           PLANET_SERVER_BINARY="$<TARGET_FILE:planet-server>")
add_dependencies(server_tests planet-server)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS server)
