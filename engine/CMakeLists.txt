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

# scenes/default.json is the built-in scene: embedded as a string literal, re-read when it
# changes (engine/scene/default_scene.cpp).
set(SLOSH_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SLOSH_DEFAULT_SCENE})
file(READ ${SLOSH_DEFAULT_SCENE} SLOSH_DEFAULT_SCENE_JSON)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/slosh_scenes/default_scene_json.hpp
     CONTENT "#pragma once\n// Generated from scenes/default.json by engine/CMakeLists.txt.\nnamespace slosh {\ninline constexpr const char* kDefaultSceneJson = R\"slosh_scene(@SLOSH_DEFAULT_SCENE_JSON@)slosh_scene\";\n}\n"
     @ONLY)
target_include_directories(slosh_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
