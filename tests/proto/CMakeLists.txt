add_executable(proto_tests
  detail_formats_test.cc
  drc_test.cc
  fpt_golden_test.cc
  fpt_test.cc
  glb_test.cc
  lattice_format_test.cc
  lod_test.cc
  numbers_test.cc
  stream_test.cc
  tile_id_test.cc
  tile_test.cc
  tileset_rules_test.cc
  tileset_test.cc
  want_queue_test.cc
)
target_link_libraries(proto_tests PRIVATE planet::proto planet::generator GTest::gtest_main
                      planet_warnings)
target_compile_definitions(proto_tests PRIVATE PLANET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(proto_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS proto)
# glb/drc tests reach the shared Draco mesh code (proto/src/draco_mesh.h) for measurements.
find_package(draco REQUIRED)
target_include_directories(proto_tests PRIVATE ${PROJECT_SOURCE_DIR}/proto/src)
target_link_libraries(proto_tests PRIVATE draco::draco)
# The tileset test reads the JSON it checks.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(proto_tests PRIVATE nlohmann_json::nlohmann_json)
