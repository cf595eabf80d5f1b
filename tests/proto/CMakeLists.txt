add_executable(proto_tests
  tile_test.cc
)
target_link_libraries(proto_tests PRIVATE planet::proto planet::generator GTest::gtest_main
                      planet_warnings)
target_compile_definitions(proto_tests PRIVATE PLANET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(proto_tests DISCOVERY_TIMEOUT 60)
