cmake_minimum_required(VERSION 3.18)
project(hmsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Link-time optimisation lets the pair loops of the plugin inline the physics core's small
# functions (the pair force, the viscosity, the artificial-stress factor). The results are
# the same bits: x86-64's baseline has no fused multiply-add to contract into, and GCC
# reorders no floating-point operation without -ffast-math.
option(HMSPH_LTO "Link-time optimisation (interprocedural), if the compiler supports it" ON)
if(HMSPH_LTO)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT _hmsph_ipo OUTPUT _hmsph_ipo_why LANGUAGES CXX)
  if(_hmsph_ipo)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "hmsph: no link-time optimisation (${_hmsph_ipo_why})")
  endif()
endif()

option(HMSPH_BUILD_PLUGIN "Build the YADE plugin libhmsph.so (needs Debian's yade 2023.02a)" ON)
option(HMSPH_BUILD_TESTS "Build the C++ unit tests" ON)
option(HMSPH_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)

include(cmake/YadeDefines.cmake)
# YADE runs on Debian's python3.11; tests and scripts use that interpreter, not
# whichever python3 comes first on PATH.
set(HMSPH_SYSTEM_PYTHON "/usr/bin/python3" CACHE FILEPATH "Debian's python3, the one YADE uses")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

# The physics core: plain C++ over Eigen, no YADE type.
add_subdirectory(pkg/hmsph/physics)

if(HMSPH_BUILD_PLUGIN)
  include(cmake/FindYade.cmake)
  find_package(Boost 1.74 REQUIRED COMPONENTS python311 serialization)
  find_package(Python3 3.11 EXACT REQUIRED COMPONENTS Development)
  # The build tree's own YADE prefix (see pkg/hmsph/CMakeLists.txt and README).
  set(HMSPH_PREFIX ${PROJECT_BINARY_DIR}/yade-prefix)
  set(HMSPH_PREFIX_LIBDIR ${HMSPH_PREFIX}/lib/x86_64-linux-gnu/yade-double)
  add_subdirectory(pkg/hmsph)
endif()

if(HMSPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(HMSPH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
