# The examples: built in repose's own tree (its CMakeLists adds this folder) or alone, against
# an installed repose:
#   cmake --install build --prefix $HOME/opt/repose
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=$HOME/opt/repose && cmake --build build-examples
cmake_minimum_required(VERSION 3.18)
if(NOT TARGET repose::engine)
  project(repose_examples CXX)
  set(CMAKE_CXX_STANDARD 17)
  find_package(repose REQUIRED COMPONENTS engine scene analysis)  # no io: no VTK needed
endif()

# 1. A scene built in code, the engine through its phases, an observer of one's own.
add_executable(energy_observer energy_observer.cpp)
target_link_libraries(energy_observer PRIVATE repose::scene repose::engine)

# 2. A sweep driver: a few scenes run in turn, their angles fitted with the analysis library.
add_executable(sweep_fit sweep_fit.cpp)
target_link_libraries(sweep_fit PRIVATE repose::scene repose::engine repose::analysis)
