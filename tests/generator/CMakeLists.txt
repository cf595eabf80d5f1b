add_executable(generator_tests
  bounds_test.cc
  golden_test.cc
  lattice_test.cc
  neighbour_test.cc
  normals_test.cc
  path_test.cc
  pointer_tree_test.cc
  stats_test.cc
  subtree_test.cc
  surface_batch_test.cc
  surface_test.cc
  vertex_test.cc
)
target_link_libraries(generator_tests PRIVATE planet::generator GTest::gtest_main planet_warnings)
gtest_discover_tests(generator_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS generator)
target_compile_definitions(generator_tests PRIVATE PLANET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME GenerationSpec.PythonReferenceReproducesGoldenCorners
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/reference_generation.py
                   ${PROJECT_SOURCE_DIR}/tests/data/golden_corners.txt
                   ${PROJECT_SOURCE_DIR}/tests/data/golden_detail_corners.txt)
else()
  message(WARNING "python3 not found: the spec's reference implementation will not run")
endif()
