# PDFRAC: bond-based peridynamics for dynamic brittle fracture, as a LAMMPS package.
# Builds LAMMPS (lmp + liblammps) with the package compiled in, the same sources as a
# loadable plugin, and the unit tests.
cmake_minimum_required(VERSION 3.16)
project(pdfrac VERSION 0.1.0 LANGUAGES C CXX)

set(PDFRAC_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(LAMMPS_SOURCE_DIR "${PDFRAC_DIR}/third_party/lammps-2026" CACHE PATH
  "LAMMPS source tree (top level, containing src/ and cmake/); tools/setup-debian.sh --lammps 2021|2025|2026 fetches Debian's")
option(PDFRAC_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(PDFRAC_BUILD_PLUGIN "Build the package also as a LAMMPS plugin (.so)" ON)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/version.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree "
    "(no src/version.h). Run tools/setup-debian.sh [--lammps 2021|2025|2026] or pass "
    "-DLAMMPS_SOURCE_DIR=<tree>.")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# LAMMPS_VERSION_NUMBER (yyyymmdd) from the tree's version.h, for src/pdfrac_compat.h
include(cmake/LammpsVersion.cmake)
pdfrac_lammps_version("${LAMMPS_SOURCE_DIR}/src/version.h" LAMMPS_VERSION_NUMBER)
# peri/pmb's per-bond breaking rule (LAMMPS 4 Jul 2026 on) comes with atom->smin
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/atom.h" _pdfrac_smin REGEX "\\*smin[;, ]")
if(_pdfrac_smin)
  set(PDFRAC_PMB_PER_BOND_S0 1)
else()
  set(PDFRAC_PMB_PER_BOND_S0 0)
endif()
# what every target compiled against this tree is told about it
set(PDFRAC_DEFINITIONS LAMMPS_VERSION_NUMBER=${LAMMPS_VERSION_NUMBER}
  PDFRAC_PMB_PER_BOND_S0=${PDFRAC_PMB_PER_BOND_S0})
message(STATUS "PDFRAC: LAMMPS tree ${LAMMPS_SOURCE_DIR}, version number ${LAMMPS_VERSION_NUMBER}, "
  "peri/pmb per-bond critical stretch ${PDFRAC_PMB_PER_BOND_S0}")

# only what the package and its comparisons need
set(BUILD_MPI ON CACHE BOOL "" FORCE)
set(BUILD_SHARED_LIBS ON CACHE BOOL "" FORCE)
set(LAMMPS_EXCEPTIONS ON CACHE BOOL "" FORCE)
set(PKG_PERI ON CACHE BOOL "" FORCE)
set(PKG_PLUGIN ON CACHE BOOL "" FORCE)
# threads: pd/bond/omp, and LAMMPS's own /omp styles (peri/pmb/omp) for comparisons
set(PKG_OPENMP ON CACHE BOOL "" FORCE)
set(PKG_KSPACE ON CACHE BOOL "" FORCE)
set(FFT FFTW3 CACHE STRING "" FORCE)
# dump image (the examples' damage maps) is in the GRAPHICS package from LAMMPS 2026 on
if(EXISTS ${LAMMPS_SOURCE_DIR}/src/GRAPHICS)
  set(PKG_GRAPHICS ON CACHE BOOL "" FORCE)
endif()
set(WITH_PNG ON CACHE BOOL "" FORCE)
set(WITH_JPEG ON CACHE BOOL "" FORCE)
set(WITH_GZIP ON CACHE BOOL "" FORCE)
set(WITH_FFMPEG OFF CACHE BOOL "" FORCE)
set(ENABLE_TESTING OFF CACHE BOOL "" FORCE)
set(BUILD_TOOLS OFF CACHE BOOL "" FORCE)
set(BUILD_DOC OFF CACHE BOOL "" FORCE)
set(DOWNLOAD_POTENTIALS OFF CACHE BOOL "" FORCE)
set(LAMMPS_MACHINE "" CACHE STRING "" FORCE)

add_subdirectory(${LAMMPS_SOURCE_DIR}/cmake lammps)
# lmp with a main that flushes the screen and the log before an abort (src/main/lmp_main.cpp);
# LAMMPS's own where a package needs its main (Kokkos, Python and MDI set-up and clean-up)
if(TARGET lmp AND NOT PKG_KOKKOS AND NOT PKG_PYTHON AND NOT PKG_MDI)
  set_property(TARGET lmp PROPERTY SOURCES ${PDFRAC_DIR}/src/main/lmp_main.cpp)
endif()

# the package's LAMMPS styles and its LAMMPS-free physics core
file(GLOB PDFRAC_STYLE_SOURCES CONFIGURE_DEPENDS ${PDFRAC_DIR}/src/*.cpp)
file(GLOB PDFRAC_CORE_SOURCES CONFIGURE_DEPENDS ${PDFRAC_DIR}/src/core/*.cpp)
target_sources(lammps PRIVATE ${PDFRAC_STYLE_SOURCES} ${PDFRAC_CORE_SOURCES})
# sqrt without the errno branch, so the bond kernels vectorise (results are unchanged)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(PDFRAC_CXX_FLAGS -fno-math-errno)
endif()
if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.18)
  set_source_files_properties(${PDFRAC_STYLE_SOURCES} ${PDFRAC_CORE_SOURCES} TARGET_DIRECTORY lammps
    PROPERTIES COMPILE_OPTIONS "${PDFRAC_CXX_FLAGS}")
else()
  target_compile_options(lammps PRIVATE ${PDFRAC_CXX_FLAGS})
endif()
target_include_directories(lammps PRIVATE ${PDFRAC_DIR}/src)
target_compile_definitions(lammps PRIVATE ${PDFRAC_DEFINITIONS})

get_directory_property(LAMMPS_STYLE_HEADERS_DIR DIRECTORY ${LAMMPS_SOURCE_DIR}/cmake
  DEFINITION LAMMPS_STYLE_HEADERS_DIR)
RegisterStyles(${PDFRAC_DIR}/src)

# the OpenMP variants need LAMMPS's OPENMP package (ThrOMP, fix omp)
if(PKG_OPENMP)
  file(GLOB PDFRAC_OMP_SOURCES CONFIGURE_DEPENDS ${PDFRAC_DIR}/src/omp/*.cpp)
  target_sources(lammps PRIVATE ${PDFRAC_OMP_SOURCES})
  target_include_directories(lammps PRIVATE ${PDFRAC_DIR}/src/omp)
  if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.18)
    set_source_files_properties(${PDFRAC_OMP_SOURCES} TARGET_DIRECTORY lammps
      PROPERTIES COMPILE_OPTIONS "${PDFRAC_CXX_FLAGS}")
  endif()
  RegisterStyles(${PDFRAC_DIR}/src/omp)
endif()
GenerateStyleHeaders(${LAMMPS_STYLE_HEADERS_DIR})

# LAMMPS-free physics core as its own library for the unit tests
add_library(pdfrac_core STATIC ${PDFRAC_CORE_SOURCES})
target_include_directories(pdfrac_core PUBLIC ${PDFRAC_DIR}/src)
set_target_properties(pdfrac_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(pdfrac_core PRIVATE ${PDFRAC_CXX_FLAGS})

if(PDFRAC_BUILD_PLUGIN)
  add_subdirectory(src/plugin)
endif()

if(PDFRAC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(unittest)
endif()
