foreach(module ${TANDEM_MODULES} apps)
  add_subdirectory(${module})
endforeach()
