# The CPU double-precision twins of every kernel (docs/kernels.md), written from the papers,
# not from the GLSL: for the tests and the benches only, never shipped with the engine.
add_library(slosh_reference STATIC grid_reference.cpp grid_mac.cpp grid_multigrid.cpp sph_reference.cpp)
target_include_directories(slosh_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slosh_reference PUBLIC slosh_engine slosh_engine_internal)
