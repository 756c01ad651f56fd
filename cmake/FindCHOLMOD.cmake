# Finds CHOLMOD (SuiteSparse; Debian: libsuitesparse-dev) and defines the imported target
# CHOLMOD::CHOLMOD, which also defines CGAL_LINKED_WITH_CHOLMOD (the package's large sparse
# Cholesky factorizations then compare CHOLMOD's fill-reducing ordering with AMD's).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION ${CHOLMOD_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR}
    INTERFACE_COMPILE_DEFINITIONS CGAL_LINKED_WITH_CHOLMOD)
endif()
