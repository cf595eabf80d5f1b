add_executable(generator_tests
  bounds_test.cc
  golden_test.cc
  neighbour_test.cc
  path_test.cc
  pointer_tree_test.cc
  stats_test.cc
  subtree_test.cc
  vertex_test.cc
)
target_link_libraries(generator_tests PRIVATE planet::generator GTest::gtest_main planet_warnings)
gtest_discover_tests(generator_tests DISCOVERY_TIMEOUT 60)
