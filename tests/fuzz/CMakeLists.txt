# libFuzzer targets (clang; -DPLANET_BUILD_FUZZERS=ON, which also instruments the libraries for
# coverage). scripts/fuzz.sh runs them with the seed corpora in corpus/<target>/; see README.md.
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)

function(planet_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

planet_fuzzer(target_fuzz planet::server)
planet_fuzzer(stream_message_fuzz planet::server)
# The parsers' headers are the server's internal ones.
target_include_directories(target_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_include_directories(stream_message_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
planet_fuzzer(tile_decoder_fuzz planet::proto)
planet_fuzzer(path_fuzz planet::generator)
planet_fuzzer(http_session_fuzz planet::server Boost::headers spdlog::spdlog)
