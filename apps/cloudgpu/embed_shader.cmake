# Writes the GLSL file IN as a C++ raw string constant into the header OUT.
file(READ ${IN} _text)
string(FIND "${_text}" ")clouds_glsl\"" _clash)
if(NOT _clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter )clouds_glsl\"")
endif()
file(WRITE ${OUT} "// Generated from clouds.comp by embed_shader.cmake: do not edit.\n#pragma once\n"
  "inline constexpr const char* kCloudsCompSource = R\"clouds_glsl(${_text})clouds_glsl\";\n")
