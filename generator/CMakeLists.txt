# planet::generator — the Fractal Planet algorithm. Depends on nothing but the standard library.
add_library(planet_generator
  src/bounds.cc
  src/lattice.cc
  src/normals.cc
  src/path.cc
  src/planet.cc
  src/pointer_tree.cc
  src/stats.cc
  src/status.cc
  src/subtree.cc
  src/surface.cc
  src/surface_descent.cc
  src/vertex.cc
)
add_library(planet::generator ALIAS planet_generator)
target_include_directories(planet_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(planet_generator PUBLIC cxx_std_20)
# Bit-identical results on every machine: no fused multiply-add contraction, no fast-math.
target_compile_options(planet_generator PRIVATE -ffp-contract=off -fno-fast-math)
target_link_libraries(planet_generator PRIVATE planet_warnings)
# The batched descent's square roots may be vectorised only if they need not set errno (they are
# never negative); the results are the same correctly rounded IEEE square roots.
set_source_files_properties(src/surface_descent.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
