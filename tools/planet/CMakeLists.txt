# planet: the command-line tool. Everything but main.cc is a library so that the tests can
# exercise the renderer's point location directly as well as the binary.
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)  # header-only (Debian libcli11-dev)

add_library(planet_cli STATIC
  commands.cc
  locator.cc
  png_writer.cc
  query_commands.cc
  render.cc
  slopes.cc
  subtree_json.cc
  tile_commands.cc
  tileset_command.cc
)
target_include_directories(planet_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(planet_cli PUBLIC planet::generator planet::proto PRIVATE nlohmann_json::nlohmann_json
                                 PNG::PNG planet_warnings)

add_executable(planet main.cc)
target_include_directories(planet PRIVATE ${CLI11_INCLUDE_DIR})
target_compile_definitions(planet PRIVATE PLANET_VERSION="${PROJECT_VERSION}")
target_link_libraries(planet PRIVATE planet_cli planet_warnings)
install(TARGETS planet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
