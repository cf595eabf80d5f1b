find_package(benchmark REQUIRED)

add_executable(planet-bench generator_bench.cc)
target_link_libraries(planet-bench PRIVATE planet::generator benchmark::benchmark planet_warnings)

add_executable(planet-whole-planet-bench whole_planet_bench.cc)
target_link_libraries(planet-whole-planet-bench PRIVATE planet::generator planet_warnings)

find_package(ZLIB REQUIRED)
add_executable(planet-proto-bench proto_bench.cc quantized_mesh.cc)
target_link_libraries(planet-proto-bench PRIVATE planet::proto benchmark::benchmark ZLIB::ZLIB
                      planet_warnings)
