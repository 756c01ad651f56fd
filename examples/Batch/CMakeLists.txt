# match_batch: runs match_meshes (or match_cortex) over a jobs file, under mpirun or alone.
# It links no geometry: each job runs the tool as a child process. The MPI part is built only
# when both MPI and Boost.MPI are found (Debian: openmpi-bin, libboost-mpi-dev); without them
# the same tool runs the jobs one after another.
add_executable(match_batch match_batch.cpp)
target_include_directories(match_batch PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_link_libraries(match_batch PRIVATE nlohmann_json::nlohmann_json)

find_package(MPI COMPONENTS CXX QUIET)
find_package(Boost QUIET COMPONENTS mpi serialization)
if(MPI_CXX_FOUND AND TARGET Boost::mpi)
  target_link_libraries(match_batch PRIVATE Boost::mpi Boost::serialization MPI::MPI_CXX)
  target_compile_definitions(match_batch PRIVATE MATCH_BATCH_WITH_MPI)
  set(MATCH_BATCH_WITH_MPI ON CACHE INTERNAL "match_batch is built with MPI")
  message(STATUS "MPI and Boost.MPI found: match_batch distributes jobs over mpirun ranks")
else()
  set(MATCH_BATCH_WITH_MPI OFF CACHE INTERNAL "match_batch is built with MPI")
  message(STATUS "MPI or Boost.MPI not found (openmpi-bin, libboost-mpi-dev): match_batch runs jobs serially")
endif()
