# Examples that use the planet the way its users do. Each runs small in CI (ctest).
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

add_executable(daisyworld daisyworld.cc)
target_include_directories(daisyworld PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(daisyworld PRIVATE planet_cli planet::generator planet_warnings)

if(PLANET_BUILD_TESTS)
  add_test(NAME LatticeExample.DaisyworldRunsSmallAndWritesItsMap
           COMMAND daisyworld --level 5 --steps 60 --size 160 -o
                   ${CMAKE_CURRENT_BINARY_DIR}/daisyworld_test.png)
  set_tests_properties(LatticeExample.DaisyworldRunsSmallAndWritesItsMap PROPERTIES
                       PASS_REGULAR_EXPRESSION "\"land_cells\"")
endif()
