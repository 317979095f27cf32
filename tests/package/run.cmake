# The package test (tests/CMakeLists.txt): installs the built engine into a fresh prefix, builds
# tests/package/consumer against it with find_package(slosh), then against the source tree with
# add_subdirectory(slosh), and runs both on the default Vulkan device.
#   cmake -DSOURCE_DIR=... -DBUILD_DIR=... -DWORK=... -DGENERATOR=... -P run.cmake
foreach(v SOURCE_DIR BUILD_DIR WORK GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run.cmake: -D${v}=... is required")
  endif()
endforeach()

function(step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package test: ${name} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "package test: ${name}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# What the package holds, and what it must not ask of a user.
foreach(f include/slosh/simulation.hpp include/slosh/scene.hpp include/slosh/version.hpp lib/libslosh.a
          lib/cmake/slosh/sloshConfig.cmake lib/cmake/slosh/sloshConfigVersion.cmake lib/cmake/slosh/sloshTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "package test: the install lacks ${f}")
  endif()
endforeach()
file(GLOB package_files ${prefix}/lib/cmake/slosh/*.cmake)
foreach(f ${package_files})
  file(READ ${f} text)
  foreach(bad nlohmann stb CLI11 Catch2 GLM_FORCE slosh_kernels ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${bad}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "package test: ${f} names '${bad}': the installed package must need only Vulkan and glm")
    endif()
  endforeach()
endforeach()

set(consumer ${SOURCE_DIR}/tests/package/consumer)
# find_package(slosh): the build-time-only dependencies are made unfindable, so the package
# provably needs none of them. No build type: the quickest compile.
step("configure against the installed package" ${CMAKE_COMMAND} -S ${consumer} -B ${WORK}/installed -G ${GENERATOR}
     -DSLOSH_MODE=package -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON
     -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_Catch2=ON)
step("build against the installed package" ${CMAKE_COMMAND} --build ${WORK}/installed)
step("run the find_package consumer" ${WORK}/installed/consumer)
message(STATUS "${step_output}")

# add_subdirectory(slosh): the engine alone, without CLI11 or Catch2.
step("configure with add_subdirectory" ${CMAKE_COMMAND} -S ${consumer} -B ${WORK}/subdirectory -G ${GENERATOR}
     -DSLOSH_MODE=subdirectory -DSLOSH_SOURCE_DIR=${SOURCE_DIR}
     -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_Catch2=ON)
step("build with add_subdirectory" ${CMAKE_COMMAND} --build ${WORK}/subdirectory)
step("run the add_subdirectory consumer" ${WORK}/subdirectory/consumer)
message(STATUS "${step_output}")
file(REMOVE_RECURSE ${WORK})
