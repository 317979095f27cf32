# slosh-bench: the benches, and the one-core CPU baselines they compare against (bench code,
# not part of the shipped engine). It reaches the engine's internals to time single passes.
add_library(slosh_baselines STATIC cpu_sph.cpp cpu_dfsph.cpp droplet.cpp)
target_include_directories(slosh_baselines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slosh_baselines PUBLIC slosh_engine slosh_engine_internal)

add_executable(slosh-bench main.cpp grid.cpp accuracy.cpp sph.cpp dam_front.cpp exchange.cpp common.cpp)
target_link_libraries(slosh-bench PRIVATE slosh_baselines slosh_reference CLI11::CLI11 nlohmann_json::nlohmann_json)
