cmake_minimum_required(VERSION 3.25)
project(slosh VERSION 0.1.0 LANGUAGES CXX)

# slosh is built as the top project (apps, tests, benches, install) or added to a game's build
# with add_subdirectory(slosh) (the engine alone, as slosh::engine). Either way the engine
# needs only the Vulkan loader, glslangValidator and glm, plus two header-only libraries used
# inside it at build time (nlohmann-json for scene files, stb for PNG); see
# docs/architecture.md "Dependencies".
option(SLOSH_BUILD_APPS "Build the slosh command-line tool and the examples" ${PROJECT_IS_TOP_LEVEL})
option(SLOSH_BUILD_BENCH "Build slosh-bench" ${PROJECT_IS_TOP_LEVEL})
option(SLOSH_BUILD_TESTS "Build the Catch2 test suite (needs the apps and the bench)" ${PROJECT_IS_TOP_LEVEL})
option(SLOSH_INSTALL "Install the engine library, its headers and the CMake package" ${PROJECT_IS_TOP_LEVEL})
if(SLOSH_BUILD_TESTS AND NOT (SLOSH_BUILD_APPS AND SLOSH_BUILD_BENCH))
  message(FATAL_ERROR "SLOSH_BUILD_TESTS=ON needs SLOSH_BUILD_APPS=ON and SLOSH_BUILD_BENCH=ON "
                      "(the tests run the slosh tool and the bench)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
if(SLOSH_BUILD_APPS OR SLOSH_BUILD_BENCH)
  find_package(CLI11 REQUIRED)
endif()

# Vulkan structs are value-initialised as {sType}: the missing-initializer warning is noise there.
# (Directory-scoped: it applies to slosh's own targets, never to a parent project's.)
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)

add_subdirectory(kernels)
add_subdirectory(engine)
if(SLOSH_BUILD_TESTS OR SLOSH_BUILD_BENCH)
  add_subdirectory(reference)
endif()
if(SLOSH_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SLOSH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SLOSH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
