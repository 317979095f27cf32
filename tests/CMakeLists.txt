find_package(Catch2 2.13 REQUIRED)
include(Catch)
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(slosh_tests ${TEST_SOURCES})
# Shared helpers are included as "support/<name>.hpp" (tests/README.md).
target_include_directories(slosh_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_tests PRIVATE slosh_engine slosh_engine_internal slosh_reference slosh_baselines Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(slosh_tests PRIVATE SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLOSH_CLI="$<TARGET_FILE:slosh>")
add_dependencies(slosh_tests slosh slosh-bench slosh_game_loop)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string operator+ at -O3 (GCC bug
# 105329); the tests build strings that way a lot.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(slosh_tests PRIVATE -Wno-restrict)
endif()
# Tests are discovered by running the binary at build time: no Vulkan objects in static
# initialisers. Slow tests carry the [slow] tag and the CTest label "slow":
# `ctest -LE slow` runs the fast set while working.
catch_discover_tests(slosh_tests TEST_SPEC "~[slow]" TEST_LIST slosh_fast_tests)
catch_discover_tests(slosh_tests TEST_SPEC "[slow]" TEST_LIST slosh_slow_tests
  PROPERTIES LABELS slow)
