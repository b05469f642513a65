# GLSL compiled to SPIR-V at build time and embedded as C arrays: target boneless_shaders gives
# the include directory holding "shaders/<name>_<stage>.h" (array k_<name>_<stage>_spv).
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)

set(boneless_shader_sources mesh.vert mesh.frag ground.vert ground.frag shadow.vert shadow.frag marker.vert marker.frag
    overlay.vert overlay.frag normals.comp)
set(shader_out ${CMAKE_CURRENT_BINARY_DIR}/include/shaders)
set(shader_headers "")
foreach(src ${boneless_shader_sources})
  string(REPLACE "." "_" var ${src})
  add_custom_command(
    OUTPUT ${shader_out}/${var}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${shader_out}
    COMMAND Vulkan::glslangValidator --target-env vulkan1.3 -V --quiet --vn k_${var}_spv
            -o ${shader_out}/${var}.h ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${CMAKE_CURRENT_SOURCE_DIR}/common.glsl
    COMMENT "glslangValidator ${src}"
    VERBATIM)
  list(APPEND shader_headers ${shader_out}/${var}.h)
endforeach()
add_custom_target(boneless_shaders_spirv DEPENDS ${shader_headers})

add_library(boneless_shaders INTERFACE)
add_dependencies(boneless_shaders boneless_shaders_spirv)
target_include_directories(boneless_shaders INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
