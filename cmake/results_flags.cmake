# The build settings that decide a run's numbers, and only those: cmake/revision.cmake hashes
# this file (with engine/, scene/, analysis/, io/, render/ and run/) into the results
# revision that keys the figure-set cache, so that adding a source file or a test to
# CMakeLists.txt does not throw finished runs away, and changing these does.
# tests/test_schema.cpp checks that CMakeLists.txt sets no optimisation or floating-point
# flag of its own.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off keeps results independent of FMA contraction choices.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -ffp-contract=off")
