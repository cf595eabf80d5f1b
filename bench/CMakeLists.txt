find_package(benchmark REQUIRED)

find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
add_executable(planet-bench generator_bench.cc surface_bench.cc)
target_link_libraries(planet-bench PRIVATE planet::generator planet::server planet::proto
                      Boost::headers spdlog::spdlog benchmark::benchmark planet_warnings)

add_executable(planet-whole-planet-bench whole_planet_bench.cc)
target_link_libraries(planet-whole-planet-bench PRIVATE planet::generator planet_warnings)

find_package(ZLIB REQUIRED)
add_executable(planet-proto-bench proto_bench.cc quantized_mesh.cc)
target_link_libraries(planet-proto-bench PRIVATE planet::proto benchmark::benchmark ZLIB::ZLIB
                      planet_warnings)

# The in-process reference of bench/server/cold.sh: the server's BuildTile + Encode and its gzip.
add_executable(planet-tile-time server/tile_time.cc)
target_include_directories(planet-tile-time PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(planet-tile-time PRIVATE planet::server planet::proto planet_warnings)
