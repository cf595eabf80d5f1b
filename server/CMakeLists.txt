# planet::server — the HTTP service (docs/api.md). Depends on planet::proto, Boost.Beast, spdlog.
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

add_library(planet_server
  src/api.cc
  src/congestion_control.cc
  src/connection_slots.cc
  src/file_write.cc
  src/http_session.cc
  src/gzip.cc
  src/heights_body.cc
  src/http_util.cc
  src/metrics.cc
  src/query_request.cc
  src/query_routes.cc
  src/request.cc
  src/send_memory.cc
  src/splice_pipes.cc
  src/simple_request.cc
  src/server.cc
  src/stream_protocol.cc
  src/stream_scheduler.cc
  src/stream_session.cc
  src/static_files.cc
  src/tile_cache.cc
  src/reply_headers.cc
  src/tile_service.cc
  src/tileset_routes.cc
  src/worker_pool.cc
)
add_library(planet::server ALIAS planet_server)
target_include_directories(planet_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(planet_server PUBLIC planet::proto Boost::headers spdlog::spdlog
                                           Threads::Threads
                                    PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json
                                            planet_warnings)

add_executable(planet-server main.cc)
target_include_directories(planet-server PRIVATE ${CLI11_INCLUDE_DIR}
                                                ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(planet-server PRIVATE planet_server planet::flags planet_warnings)

# `cmake --install build --prefix P`: the programs in P/bin, the viewer (web/dist, when built) in
# P/share/fractal-planet/web, where planet-server finds it without --web-root.
install(TARGETS planet-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/dist/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fractal-planet/web OPTIONAL)
