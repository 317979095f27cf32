# The apps use only the public engine (engine/include/slosh); the bench is its own target
# (bench/), since it times single passes through the internals.
add_executable(slosh slosh/main.cpp)
target_link_libraries(slosh PRIVATE slosh::engine CLI11::CLI11)
add_executable(slosh_game_loop examples/game_loop.cpp)
target_link_libraries(slosh_game_loop PRIVATE slosh::engine)
