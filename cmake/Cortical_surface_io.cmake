# Libraries of the Cortical_surface_matching readers and writers (IO/*.h): libgiftiio for
# GIfTI (Debian libgiftiio-dev; it links expat, niftiio/znz and zlib, whose headers its own
# header includes) and zlib for the gzip-compressed FreeSurfer, mz3, OBJ and text files.
# Defines the INTERFACE target `cortical_surface_io` (plain library paths, so that it works in
# every directory that links it). Include it from the package's subdirectories.
if(NOT TARGET cortical_surface_io)
  require_package(ZLIB "zlib1g-dev")
  find_path(GIFTIIO_INCLUDE_DIR gifti_io.h PATH_SUFFIXES gifti)
  find_library(GIFTIIO_LIBRARY giftiio)
  find_path(NIFTI1_IO_INCLUDE_DIR nifti1_io.h PATH_SUFFIXES nifti)
  find_library(NIFTIIO_LIBRARY niftiio)
  find_library(ZNZ_LIBRARY znz)
  find_path(EXPAT_HEADER_DIR expat.h)
  find_library(EXPAT_LIBRARY_FILE expat)
  foreach(v GIFTIIO_INCLUDE_DIR GIFTIIO_LIBRARY NIFTI1_IO_INCLUDE_DIR NIFTIIO_LIBRARY ZNZ_LIBRARY
            EXPAT_HEADER_DIR EXPAT_LIBRARY_FILE)
    if(NOT ${v})
      message(FATAL_ERROR "Missing dependency of the cortical surface readers (${v}): install "
                          "the Debian packages 'libgiftiio-dev libexpat1-dev libniftiio-dev' "
                          "(scripts/setup does this).")
    endif()
  endforeach()
  add_library(cortical_surface_io INTERFACE)
  target_include_directories(cortical_surface_io INTERFACE ${GIFTIIO_INCLUDE_DIR}
                             ${NIFTI1_IO_INCLUDE_DIR} ${EXPAT_HEADER_DIR})
  target_link_libraries(cortical_surface_io INTERFACE ${GIFTIIO_LIBRARY} ${NIFTIIO_LIBRARY}
                        ${ZNZ_LIBRARY} ${EXPAT_LIBRARY_FILE} ${ZLIB_LIBRARIES} m)
  target_include_directories(cortical_surface_io INTERFACE ${ZLIB_INCLUDE_DIRS})
endif()
