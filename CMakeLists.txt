cmake_minimum_required(VERSION 3.24)
project(cotransport VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COTRANSPORT_BUILD_TESTS "Build the GoogleTest suite" ON)

# Every dependency is a Debian package; nothing is fetched at configure time.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
# Double precision: the single-precision build drifts ~7e-6 m in final error
# over 4e5 steps, which is above the 1e-6 m the theory checks hold us to.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
add_library(Bullet::Bullet ALIAS PkgConfig::BULLET)

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-adds: a campaign's draws and a run's numbers stay the
# same bits on machines whose compilers would fuse them (aarch64 and
# x86-64 with -march=native do, a plain x86-64 build does not), so results
# merged from a cluster's nodes do not depend on which node ran a shard.
add_compile_options(-ffp-contract=off)
# The layers are static libraries, and the renderer's are linked into a
# module that `cotransport` opens at run time (docs/architecture.md).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(cmake/layers.cmake)
add_subdirectory(controllers)
add_subdirectory(physics)
add_subdirectory(app)
add_subdirectory(python)

if(COTRANSPORT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# After every target exists: what each layer links, for the boundary test.
cotransport_write_layer_links()
