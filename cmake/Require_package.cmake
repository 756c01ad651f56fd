# require_package(NAME DEBIAN_PACKAGE [CONFIG]): find_package(NAME), or stop configuring with
# a message naming the Debian package that provides it.
macro(require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "Missing dependency ${name}: install the Debian package "
                        "'${debian_package}' (scripts/setup does this).")
  endif()
endmacro()
