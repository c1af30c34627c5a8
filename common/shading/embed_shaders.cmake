# Writes OUT, a C++ source holding the text of every DIR/*.sl, for embedded_shaders.h:
# the binaries carry the standard shaders, so no machine needs a shader folder.
file(GLOB files "${DIR}/*.sl")
list(SORT files)
set(body "")
foreach(f ${files})
  get_filename_component(name "${f}" NAME_WE)
  file(READ "${f}" text)
  string(APPEND body "    {\"${name}\", R\"reyes_sl(${text})reyes_sl\"},\n")
endforeach()
file(WRITE "${OUT}.tmp" "// Generated from shaders/*.sl by common/shading/embed_shaders.cmake. Do not edit.\n#include \"common/shading/embedded_shaders.h\"\n\nnamespace reyes {\n\nconst std::vector<EmbeddedShader>& embedded_shaders() {\n  static const std::vector<EmbeddedShader> kShaders = {\n${body}  };\n  return kShaders;\n}\n\n}  // namespace reyes\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
