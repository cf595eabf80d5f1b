add_executable(planet main.cc)
target_link_libraries(planet PRIVATE planet::generator)
