# planet::proto — the wire formats (proto/SPEC.md). Depends on planet::generator and Draco.
find_package(draco REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # the glb JSON chunk

add_library(planet_proto
  src/drc.cc
  src/draco_mesh.cc
  src/formats.cc
  src/fpt.cc
  src/fpt_codec.cc
  src/glb.cc
  src/glb_json.cc
  src/lattice_format.cc
  src/lod.cc
  src/numbers.cc
  src/query_json.cc
  src/quantization.cc
  src/stream.cc
  src/tile.cc
  src/tile_id.cc
  src/tileset.cc
)
add_library(planet::proto ALIAS planet_proto)
target_include_directories(planet_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(planet_proto PUBLIC cxx_std_20)
# The fpt decoder rebuilds positions with the generator's exact operations.
target_compile_options(planet_proto PRIVATE -ffp-contract=off -fno-fast-math)
target_link_libraries(planet_proto PUBLIC planet::generator PRIVATE draco::draco planet_warnings)
target_link_libraries(planet_proto PRIVATE nlohmann_json::nlohmann_json)
