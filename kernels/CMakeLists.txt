# Every kernels/*.comp is compiled to SPIR-V at build time into the build tree, as a
# header holding a uint32_t array (glslangValidator --vn), and embedded in the library.
file(GLOB KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)
file(GLOB KERNEL_INCLUDES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${GEN_DIR}/slosh_kernels)

set(KERNEL_HEADERS "")
set(REGISTRY_INCLUDES "")
set(REGISTRY_ENTRIES "")
foreach(src ${KERNEL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  set(out ${GEN_DIR}/slosh_kernels/${name}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR}
            --vn spv_${name} -o ${out} ${src}
    DEPENDS ${src} ${KERNEL_INCLUDES}
    COMMENT "GLSL -> SPIR-V: ${name}"
    VERBATIM)
  list(APPEND KERNEL_HEADERS ${out})
  string(APPEND REGISTRY_INCLUDES "#include \"slosh_kernels/${name}.h\"\n")
  string(APPEND REGISTRY_ENTRIES "    {\"${name}\", spv_${name}, sizeof(spv_${name}) / sizeof(uint32_t)},\n")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/registry.hpp.in ${GEN_DIR}/slosh_kernels/registry.hpp @ONLY)

add_custom_target(slosh_kernels_spirv DEPENDS ${KERNEL_HEADERS})
add_library(slosh_kernels INTERFACE)
target_include_directories(slosh_kernels INTERFACE ${GEN_DIR})
add_dependencies(slosh_kernels slosh_kernels_spirv)
