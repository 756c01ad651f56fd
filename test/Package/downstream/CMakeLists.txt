# A project that uses the installed library, as a user's would.
cmake_minimum_required(VERSION 3.16)
project(Deformable_shape_analysis_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Deformable_shape_analysis CONFIG REQUIRED COMPONENTS Volumetric)
add_executable(downstream_fairing fairing.cpp)
target_link_libraries(downstream_fairing PRIVATE Deformable_shape_analysis::Deformable_shape_analysis)
add_executable(downstream_volumetric volumetric.cpp)
target_link_libraries(downstream_volumetric PRIVATE Deformable_shape_analysis::Volumetric)
