# cloudgpu: the GLSL port (clouds.comp) and its headless EGL host. clouds.comp is embedded
# into the program at build time, so the binary runs from anywhere (the device machine, an
# installed prefix); --shader compiles another file instead. The host is a static library
# too, so that the port suite (tests/gpu) renders every scene and variant in one process.
set(_comp ${CMAKE_CURRENT_SOURCE_DIR}/clouds.comp)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/clouds_comp_source.h)
add_custom_command(OUTPUT ${_gen}
  COMMAND ${CMAKE_COMMAND} -DIN=${_comp} -DOUT=${_gen} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake
  DEPENDS ${_comp} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shader.cmake
  COMMENT "Embedding clouds.comp")
add_library(cloudgpu_port STATIC egl_context.cpp gl_port.cpp ${_gen})
target_include_directories(cloudgpu_port PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(cloudgpu_port PRIVATE -Wall -Wextra)
target_link_libraries(cloudgpu_port PUBLIC clouds PkgConfig::epoxy)

add_executable(cloudgpu main.cpp)
target_compile_options(cloudgpu PRIVATE -Wall -Wextra)
target_include_directories(cloudgpu PRIVATE ${PROJECT_SOURCE_DIR}/apps)  # (common/: flags shared with cloudrender)
target_link_libraries(cloudgpu PRIVATE cloudgpu_port CLI11::CLI11)
install(TARGETS cloudgpu RUNTIME DESTINATION bin)
