# Compiles a GLSL shader to SPIR-V, validates it with spirv-val, and embeds it as a
# C array so the binary never looks shaders up at run time.
function(pem_add_shader out_list source)
  get_filename_component(name ${source} NAME)
  string(REPLACE "." "_" var ${name})
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/${name}.spv)
  set(header ${CMAKE_CURRENT_BINARY_DIR}/include/shaders/${name}.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/include/shaders
    COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.1 -I${CMAKE_CURRENT_SOURCE_DIR} -o ${spv} ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    COMMAND ${SPIRV_VAL} --target-env vulkan1.1 ${spv}
    COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.1 -I${CMAKE_CURRENT_SOURCE_DIR} --vn ${var} -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${PEM_SHADER_INCLUDES}
    COMMENT "Compiling shader ${name}"
    VERBATIM)
  set(${out_list} ${${out_list}} ${header} PARENT_SCOPE)
endfunction()
