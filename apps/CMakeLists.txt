add_executable(slosh slosh/main.cpp slosh/bench.cpp slosh/bench_sph.cpp slosh/bench_common.cpp)
target_link_libraries(slosh PRIVATE slosh_engine slosh_engine_internal CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(slosh_game_loop examples/game_loop.cpp)
target_link_libraries(slosh_game_loop PRIVATE slosh_engine)
