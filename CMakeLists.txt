cmake_minimum_required(VERSION 3.16)
project(Deformable_shape_analysis VERSION 0.1 LANGUAGES CXX)

# A header-only CGAL-style package set; this file builds its examples, tools, tests and
# benchmarks. Every executable goes to build/bin/.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 keeps CGAL/Eigen template builds tolerable on small machines at near -O3 speed.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CTest)  # before the dependencies: defines BUILD_TESTING (ON by default)

# -DDSA_SANITIZE=ON: every tool, test and benchmark built with AddressSanitizer (memory errors,
# leaks) and UndefinedBehaviorSanitizer (overflow, bad shifts, misaligned or null access), which
# abort on the first report (scripts/test-sanitizers builds and runs a fast subset so).
option(DSA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(DSA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(Require_package)
include(Package_targets)
require_library(gmp gmp.h "libgmp-dev")
require_library(mpfr mpfr.h "libmpfr-dev")
require_package(Boost "libboost-dev")
require_package(Eigen3 "libeigen3-dev" CONFIG)
require_package(TetGen "libtet1.5-dev")
require_package(CGAL "libcgal-dev" CONFIG)
# nlohmann's JSON library (header-only): the tools' and benchmarks' reports (examples/common/Json_report.h).
require_package(nlohmann_json "nlohmann-json3-dev" 3 CONFIG)
# Spectra (header-only, Eigen only): sparse symmetric eigensolvers for the spectral start.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h)
if(NOT SPECTRA_INCLUDE_DIR)
  message(FATAL_ERROR "Missing dependency Spectra: install the Debian package 'libspectra-dev' "
                      "(scripts/setup does this).")
endif()
find_package(TBB CONFIG QUIET)
find_package(CHOLMOD QUIET)

# The library: one interface target for the header-only packages, and one for the component
# that needs TetGen (the volumetric prior), so that only its users depend on TetGen.
add_library(deformable_shapes INTERFACE)
target_include_directories(deformable_shapes INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:include>)
target_link_libraries(deformable_shapes INTERFACE CGAL::CGAL Eigen3::Eigen)
target_include_directories(deformable_shapes SYSTEM INTERFACE $<BUILD_INTERFACE:${SPECTRA_INCLUDE_DIR}>)
if(TBB_FOUND)
  target_link_libraries(deformable_shapes INTERFACE TBB::tbb)
  target_compile_definitions(deformable_shapes INTERFACE CGAL_LINKED_WITH_TBB)
  message(STATUS "TBB found: parallel loops enabled")
else()
  message(STATUS "TBB not found (libtbb-dev): loops run sequentially")
endif()
if(CHOLMOD_FOUND)
  target_link_libraries(deformable_shapes INTERFACE CHOLMOD::CHOLMOD)
  message(STATUS "CHOLMOD found: its fill-reducing ordering is used where it beats AMD")
else()
  message(STATUS "CHOLMOD not found (libsuitesparse-dev): sparse Cholesky with AMD ordering only")
endif()
add_library(deformable_shapes_volumetric INTERFACE)
target_link_libraries(deformable_shapes_volumetric INTERFACE deformable_shapes TetGen::TetGen)
set_target_properties(deformable_shapes PROPERTIES EXPORT_NAME Deformable_shape_analysis)
set_target_properties(deformable_shapes_volumetric PROPERTIES EXPORT_NAME Volumetric)
include(Package_install)

# CGAL's sample meshes (Debian's libcgal-demo) are unpacked into the build tree for tests,
# the demo and benchmarks; code that needs them skips cleanly when they are absent.
set(CGAL_DATA_ARCHIVE /usr/share/doc/libcgal-dev/data.tar.gz)
set(CGAL_SAMPLE_MESH_DIR ${CMAKE_BINARY_DIR}/cgal_data/data/meshes)
if(EXISTS ${CGAL_DATA_ARCHIVE} AND NOT EXISTS ${CGAL_SAMPLE_MESH_DIR})
  file(ARCHIVE_EXTRACT INPUT ${CGAL_DATA_ARCHIVE} DESTINATION ${CMAKE_BINARY_DIR}/cgal_data
       PATTERNS "data/meshes/*")
endif()
get_filename_component(SHARED_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared/data ABSOLUTE)

# Locations of data known at build time, for tests and benchmarks.
add_library(deformable_shapes_data_paths INTERFACE)
target_compile_definitions(deformable_shapes_data_paths INTERFACE
  CGAL_SAMPLE_MESH_DIR="${CGAL_SAMPLE_MESH_DIR}"
  SHARED_DATA_DIR="${SHARED_DATA_DIR}"
  PROJECT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Each package adds its own examples/, test/ and benchmark/ subdirectory.
foreach(area examples test benchmark)
  file(GLOB package_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*)
  foreach(dir ${package_dirs})
    if(EXISTS ${dir}/CMakeLists.txt)
      if(area STREQUAL "test" AND NOT BUILD_TESTING)
        continue()
      endif()
      add_subdirectory(${dir})
    endif()
  endforeach()
endforeach()
