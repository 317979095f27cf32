file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slosh_engine STATIC ${ENGINE_SOURCES})
target_include_directories(slosh_engine
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${STB_INCLUDE_DIR})
# Tests, the reference and the bench reach the internals (gpu, grid, sph, frame) through this
# second target's include path; the apps and users see only include/slosh.
add_library(slosh_engine_internal INTERFACE)
target_include_directories(slosh_engine_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_engine
  PUBLIC glm::glm Vulkan::Vulkan Threads::Threads
  PRIVATE slosh_kernels nlohmann_json::nlohmann_json)
target_compile_definitions(slosh_engine PUBLIC GLM_FORCE_XYZW_ONLY)
