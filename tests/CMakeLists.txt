find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(generator)
add_subdirectory(tools)
