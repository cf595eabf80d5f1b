# planet::client — the C++ game client: level-of-detail selection, tile cache, stream and HTTP
# transports (proto/STREAM.md, docs/api.md); and planet-client, the demo that flies a camera.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

add_library(planet_client
  src/client.cc
  src/flight.cc
  src/http_transport.cc
  src/planet_metadata.cc
  src/queries.cc
  src/stream_transport.cc
  src/tile_cache.cc
  src/transport.cc
  src/transport_core.cc
)
add_library(planet::client ALIAS planet_client)
target_include_directories(planet_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(planet_client PUBLIC planet::proto Threads::Threads
                                    PRIVATE Boost::headers nlohmann_json::nlohmann_json
                                            planet_warnings)

add_executable(planet-client main.cc)
target_include_directories(planet-client PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(planet-client PRIVATE planet_client planet::flags nlohmann_json::nlohmann_json
                                            planet_warnings)
install(TARGETS planet-client RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
