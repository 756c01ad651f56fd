# require_package(NAME DEBIAN_PACKAGE [CONFIG]): find_package(NAME), or stop configuring with
# a message naming the Debian package that provides it.
macro(require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "Missing dependency ${name}: install the Debian package "
                        "'${debian_package}' (scripts/setup does this).")
  endif()
endmacro()

# require_library(LIBRARY HEADER DEBIAN_PACKAGE): a plain check that a C library and its header
# are installed (CGAL's own configuration then links it).
macro(require_library library header debian_package)
  find_library(${library}_LIBRARY_FILE NAMES ${library})
  find_path(${library}_HEADER_DIR ${header})
  if(NOT ${library}_LIBRARY_FILE OR NOT ${library}_HEADER_DIR)
    message(FATAL_ERROR "Missing dependency ${library}: install the Debian package "
                        "'${debian_package}' (scripts/setup does this).")
  endif()
endmacro()
