# cloudgpu: the GLSL port (clouds.comp) and its headless EGL host. clouds.comp is embedded
# into the program at build time, so the binary runs from anywhere (the device machine, an
# installed prefix); --shader compiles another file instead.
set(_comp ${CMAKE_CURRENT_SOURCE_DIR}/clouds.comp)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/clouds_comp_source.h)
add_custom_command(OUTPUT ${_gen}
  COMMAND ${CMAKE_COMMAND} -DIN=${_comp} -DOUT=${_gen} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake
  DEPENDS ${_comp} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake
  COMMENT "Embedding clouds.comp")
add_executable(cloudgpu main.cpp egl_context.cpp gl_port.cpp ${_gen})
target_include_directories(cloudgpu PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(cloudgpu PRIVATE -Wall -Wextra)
target_link_libraries(cloudgpu PRIVATE clouds CLI11::CLI11 PkgConfig::epoxy)
install(TARGETS cloudgpu RUNTIME DESTINATION bin)
