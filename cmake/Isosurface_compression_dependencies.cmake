# Libraries of the Isosurface_compression package beyond the common ones: zlib (stream
# checksum, compressed MetaImage volumes), and for the isocodec tool and benchmark: nifti2
# (NIfTI volumes), OpenVDB (.vdb grids), liblzma (xz baseline) and Draco (the
# mesh-compression peer). Included from the package's subdirectories only (imported targets
# are directory-scoped, so each includes it).
require_package(ZLIB "zlib1g-dev")
find_path(NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(NIFTI2_LIBRARY nifti2)
if(NIFTI2_INCLUDE_DIR AND NIFTI2_LIBRARY AND NOT TARGET isocodec_nifti)
  add_library(isocodec_nifti INTERFACE)
  target_include_directories(isocodec_nifti INTERFACE ${NIFTI2_INCLUDE_DIR})
  target_link_libraries(isocodec_nifti INTERFACE ${NIFTI2_LIBRARY} ZLIB::ZLIB m)
  target_compile_definitions(isocodec_nifti INTERFACE ISOCODEC_WITH_NIFTI)
elseif(NOT NIFTI2_LIBRARY)
  message(STATUS "nifti2 not found (libnifti2-dev): isocodec reads no NIfTI volumes")
endif()
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OPENVDB_LIBRARY openvdb)
find_library(IMATH_LIBRARY NAMES Imath-3_1 Imath)
find_package(TBB CONFIG QUIET)
if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY AND IMATH_LIBRARY AND TARGET TBB::tbb
   AND NOT TARGET isocodec_openvdb)
  add_library(isocodec_openvdb INTERFACE)
  target_include_directories(isocodec_openvdb INTERFACE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(isocodec_openvdb INTERFACE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb)
  target_compile_definitions(isocodec_openvdb INTERFACE ISOCODEC_WITH_OPENVDB)
elseif(NOT OPENVDB_LIBRARY)
  message(STATUS "OpenVDB not found (libopenvdb-dev): isocodec reads no .vdb volumes")
endif()
find_package(LibLZMA QUIET)
find_package(draco CONFIG QUIET)
