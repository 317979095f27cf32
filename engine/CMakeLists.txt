file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slosh_engine STATIC ${ENGINE_SOURCES})
# Users link slosh::engine, the same name from add_subdirectory(slosh) and from
# find_package(slosh); the library file is libslosh.a.
add_library(slosh::engine ALIAS slosh_engine)
set_target_properties(slosh_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME slosh)
include(GNUInstallDirs)
target_include_directories(slosh_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${STB_INCLUDE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The public headers are C++20 (std::span, designated initialisers) and use glm; nothing else
# reaches a user: the kernels (SPIR-V embedded in the library), nlohmann-json and stb are
# build-time only (BUILD_INTERFACE: not in the installed package), and no compile definition
# is public (glm's types keep their r/g/b and s/t/p names in users' code).
target_compile_features(slosh_engine PUBLIC cxx_std_20)
target_link_libraries(slosh_engine
  PUBLIC glm::glm
  PRIVATE Vulkan::Vulkan Threads::Threads
          $<BUILD_INTERFACE:slosh_kernels> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The version: the project's (CMakeLists.txt) and, when the sources are a git checkout, `git
# describe` at build time (rewritten only when it changes, so an unchanged tree rebuilds nothing).
set(SLOSH_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/slosh_git.h)
add_custom_target(slosh_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${SLOSH_GIT_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_version.cmake
  BYPRODUCTS ${SLOSH_GIT_HEADER}
  COMMENT "slosh: git describe"
  VERBATIM)
add_dependencies(slosh_engine slosh_git_version)
target_compile_definitions(slosh_engine PRIVATE SLOSH_VERSION="${PROJECT_VERSION}")

# Tests, the reference and the bench reach the internals (gpu, grid, sph, frame) through this
# second target's include path; the apps and users see only include/slosh.
add_library(slosh_engine_internal INTERFACE)
target_include_directories(slosh_engine_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_engine_internal INTERFACE Vulkan::Vulkan)

if(SLOSH_INSTALL)
  include(CMakePackageConfigHelpers)
  set(SLOSH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/slosh)
  install(TARGETS slosh_engine EXPORT sloshTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/slosh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT sloshTargets NAMESPACE slosh:: DESTINATION ${SLOSH_CMAKE_DIR})
  configure_package_config_file(sloshConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sloshConfig.cmake
    INSTALL_DESTINATION ${SLOSH_CMAKE_DIR})
  # 0.x: a new minor version may change the API.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sloshConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sloshConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sloshConfigVersion.cmake
    DESTINATION ${SLOSH_CMAKE_DIR})
endif()

# scenes/default.json is the built-in scene: embedded as a string literal, re-read when it
# changes (engine/scene/default_scene.cpp).
set(SLOSH_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SLOSH_DEFAULT_SCENE})
file(READ ${SLOSH_DEFAULT_SCENE} SLOSH_DEFAULT_SCENE_JSON)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/slosh_scenes/default_scene_json.hpp
     CONTENT "#pragma once\n// Generated from scenes/default.json by engine/CMakeLists.txt.\nnamespace slosh {\ninline constexpr const char* kDefaultSceneJson = R\"slosh_scene(@SLOSH_DEFAULT_SCENE_JSON@)slosh_scene\";\n}\n"
     @ONLY)
# (generated/ is on slosh_engine's private include path, above.)
