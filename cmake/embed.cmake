# Writes OUT, a C++ file defining slc::prelude::glsl() and stdlibSl() from the files.
file(READ "${GLSL}" glsl_text)
file(READ "${SL}" sl_text)
file(WRITE "${OUT}" "// Generated from glsl_prelude/ at build time; do not edit.\n"
  "#include \"prelude_sources.h\"\n"
  "namespace slc::prelude {\n"
  "const char* glsl() { return R\"slvk_embed(${glsl_text})slvk_embed\"; }\n"
  "const char* stdlibSl() { return R\"slvk_embed(${sl_text})slvk_embed\"; }\n"
  "}\n")
