cmake_minimum_required(VERSION 3.18)
project(repose VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off keeps results independent of FMA contraction choices.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -ffp-contract=off")
add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

# The git revision and build time go into every output.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE REPOSE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT REPOSE_GIT_REVISION)
  set(REPOSE_GIT_REVISION "unknown")
endif()
configure_file(app/version.hpp.in ${CMAKE_BINARY_DIR}/generated/version.hpp @ONLY)

# engine: physics only (no VTK, no files).
add_library(repose_engine STATIC
  engine/json_reader.cpp
  engine/scene_json.cpp
  engine/contact_constants.cpp
  engine/neighbour_list.cpp
  engine/fill.cpp
  engine/engine.cpp
  engine/run_phases.cpp)
target_include_directories(repose_engine PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/engine)
target_link_libraries(repose_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

# analysis: angles and fits from snapshots (no VTK, no engine internals).
add_library(repose_analysis STATIC
  analysis/slice_angle.cpp analysis/statistics.cpp analysis/least_squares.cpp analysis/profile_fit.cpp
  analysis/angle_meter.cpp analysis/theory.cpp analysis/curve_fits.cpp)
target_include_directories(repose_analysis PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(repose_analysis PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

# io: snapshot files (VTK XML), atomic writes.
add_library(repose_io STATIC io/atomic_file.cpp io/snapshot_vtp.cpp io/snapshot_writer.cpp)
target_include_directories(repose_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(repose_io PUBLIC repose_engine VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

add_executable(repose app/main.cpp app/run_command.cpp app/bench_command.cpp app/describe.cpp app/memory.cpp app/analysis_commands.cpp)
target_include_directories(repose PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(repose PRIVATE repose_io repose_analysis CLI11::CLI11)
vtk_module_autoinit(TARGETS repose MODULES VTK::IOXML)

enable_testing()
add_subdirectory(tests)
