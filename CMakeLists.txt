cmake_minimum_required(VERSION 3.25)
project(Granum VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANUM_BUILD_TESTS "Build the test suite" ON)
option(GRANUM_BUILD_BENCHMARKS "Build benchmarks" ON)
option(GRANUM_WERROR "Treat warnings in Granum's own code as errors" OFF)
option(GRANUM_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
# -march=native: the kernels use this CPU's vector units and FMA (+5-10 % on the drum benchmark, docs/performance.md).
# Binaries then run only on CPUs like this one, and results differ in the last bits from a portable build (FMA
# contraction); a given build stays bit-for-bit deterministic for any thread count.
option(GRANUM_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
# AVX2 copies (without FMA: the same bits) of libgranum's engine (lib/glibc-hwcaps/x86-64-v3, taken by the dynamic
# loader) and of the plugins that ask for them (isa-avx2/, taken by Granum's loader: registry/plugin_isa.hpp), on
# CPUs that have AVX2: +19-24 % on the drum benchmark (docs/performance.md). A native build is already as wide.
if(GRANUM_NATIVE OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(GRANUM_ISA_VARIANTS_DEFAULT OFF)
else()
  set(GRANUM_ISA_VARIANTS_DEFAULT ON)
endif()
option(GRANUM_ISA_VARIANTS "Build AVX2 copies of the engine and of the plugins that ask for them" ${GRANUM_ISA_VARIANTS_DEFAULT})

include(GNUInstallDirs)
set(GRANUM_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/granum/plugins")
set(GRANUM_SHARE_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/granum")
# Plugins of the build tree land in one folder so the CLI and tests find them without installing.
set(GRANUM_BUILD_PLUGIN_DIR "${CMAKE_BINARY_DIR}/plugins")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP)

# MPI deals the runs of a campaign or a simulation-backed trace over ranks (docs/scaling.md). Optional: AUTO uses it
# when find_package(MPI) finds it, ON requires it, OFF builds without it (mpirun is then refused, not misused).
set(GRANUM_WITH_MPI AUTO CACHE STRING "Build the MPI run farm: AUTO, ON or OFF")
set_property(CACHE GRANUM_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
# Granum calls MPI's C API from C++: the CXX component (the project enables no C compiler), without the deprecated
# C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON CACHE BOOL "Build without the MPI-2 C++ bindings")
set(GRANUM_MPI_FOUND OFF)
if(GRANUM_WITH_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
  set(GRANUM_MPI_FOUND ${MPI_CXX_FOUND})
elseif(GRANUM_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(GRANUM_MPI_FOUND ON)
endif()
message(STATUS "Granum MPI run farm: ${GRANUM_MPI_FOUND} (GRANUM_WITH_MPI=${GRANUM_WITH_MPI})")

# std::sqrt is one instruction only without errno: with it, GCC adds a test and a library call for negative
# arguments after every square root of the contact kernels (measured on the contact kernel,
# docs/performance.md). Results are the same bit for bit (sqrt is correctly rounded either way); nothing in Granum
# reads errno after a math function.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)

# Warnings for Granum's own code only (never for third-party headers: they come in as SYSTEM).
add_library(granum_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false -Wrestrict positives inside <string> at -O2/-O3 (GCC bug 105329).
target_compile_options(granum_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(GRANUM_WERROR)
  target_compile_options(granum_warnings INTERFACE -Werror)
endif()
if(GRANUM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRANUM_NATIVE)
  add_compile_options(-march=native)
  # GCC 12 reports false -Wmaybe-uninitialized positives inside its own avx512fintrin.h when Eigen's AVX-512 paths
  # are inlined (GCC bug 105593).
  target_compile_options(granum_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

include(share/cmake/GranumPlugin.cmake)  # granum_add_plugin(), granum_isa_avx2_flags() (framework/ uses it too)
add_subdirectory(framework)
add_subdirectory(plugins)

if(GRANUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANUM_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt")
  add_subdirectory(benchmarks)
endif()

install(DIRECTORY share/ DESTINATION ${GRANUM_SHARE_INSTALL_DIR} PATTERN "cmake" EXCLUDE)
include(cmake/GranumInstall.cmake)
