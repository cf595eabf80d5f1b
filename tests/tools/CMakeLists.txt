# Tests of the `planet` tool: the built binary end to end (planet_cli_test.cc, run as a child
# process) and the tool's internals through its library, planet_cli.
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)

add_executable(planet_cli_tests
  locator_test.cc
  planet_cli_test.cc
  planet_export_test.cc
  planet_slopes_test.cc
  query_cli_test.cc
  planet_tileset_test.cc
)
target_link_libraries(planet_cli_tests PRIVATE planet_cli planet::generator planet::proto
                      nlohmann_json::nlohmann_json PNG::PNG GTest::gtest_main planet_warnings)
target_compile_definitions(planet_cli_tests PRIVATE PLANET_BINARY="$<TARGET_FILE:planet>")
add_dependencies(planet_cli_tests planet)
gtest_discover_tests(planet_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
