# The apps use only the public engine (engine/include/slosh); the bench is its own target
# (bench/), since it times single passes through the internals. The CLI writes its logs and
# sidecars (run.json, bake sidecars) with nlohmann-json.
add_executable(slosh slosh/main.cpp slosh/common.cpp slosh/run.cpp slosh/bake.cpp slosh/sweep.cpp)
target_link_libraries(slosh PRIVATE slosh::engine CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(slosh_game_loop examples/game_loop.cpp)
target_link_libraries(slosh_game_loop PRIVATE slosh::engine)
add_executable(slosh_gameplay examples/gameplay.cpp)
target_link_libraries(slosh_gameplay PRIVATE slosh::engine)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string operator+ (GCC bug 105329);
# the CLI builds its log lines that way.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(slosh PRIVATE -Wno-restrict)
endif()
