# Applies STEADYHAND_SANITIZE to everything built after this point.
if(STEADYHAND_SANITIZE)
  string(REPLACE ";" "," _sh_san "${STEADYHAND_SANITIZE}")
  add_compile_options(-fsanitize=${_sh_san} -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=${_sh_san})
  message(STATUS "steadyhand: sanitizers ${_sh_san}")
endif()
