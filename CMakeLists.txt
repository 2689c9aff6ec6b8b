cmake_minimum_required(VERSION 3.25)
project(sandglass VERSION 0.1.0 LANGUAGES CXX)

option(SANDGLASS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SANDGLASS_BUILD_BENCH "Build the benchmarks" ON)
option(SANDGLASS_OPENMP "Use OpenMP threads" ON)
option(SANDGLASS_WERROR "Treat warnings as errors" OFF)
option(SANDGLASS_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SANDGLASS_BUILD_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(SANDGLASS_PYTHON "Build the Python module (python/) when pybind11, Python and NumPy are found" ON)
option(SANDGLASS_NATIVE "Tune for this machine's CPU (-march=native): faster, not portable" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
if(SANDGLASS_OPENMP)
  find_package(OpenMP REQUIRED)
endif()
# Open MPI (optional): `mpirun -n N sandglass study` shares the runs between ranks
option(SANDGLASS_MPI "Use MPI for studies when found" ON)
set(SANDGLASS_MPI_FOUND OFF)
# (FindMPI fails hard where the mpicxx wrapper exists without its headers: look for mpi.h first)
find_file(SANDGLASS_MPI_HEADER mpi.h
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openmpi/include
                /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/openmpi /usr/include/openmpi
                /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/mpich /usr/include)
if(SANDGLASS_MPI AND SANDGLASS_MPI_HEADER)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(SANDGLASS_MPI_FOUND ON)
  endif()
endif()
message(STATUS "sandglass: MPI for studies: ${SANDGLASS_MPI_FOUND}")

# The Python module (optional, on when found): pybind11 and NumPy from Debian, for Debian's own
# interpreter where it exists (its python3-numpy and python3-pytest belong to it, not to another
# python3 earlier on PATH).
set(SANDGLASS_PYTHON_FOUND OFF)
if(SANDGLASS_PYTHON AND NOT SANDGLASS_SANITIZE AND NOT SANDGLASS_BUILD_FUZZ)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(Python_FOUND AND Python_NumPy_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND)
      set(SANDGLASS_PYTHON_FOUND ON)
    endif()
  endif()
endif()
message(STATUS "sandglass: Python module: ${SANDGLASS_PYTHON_FOUND}")

# sqrt without the errno branch (the engine never reads errno): an inlined instruction.
# -fno-trapping-math: no code relies on floating-point traps or exception flags, and it lets the
# compiler execute both sides of a select (the contact law's batches vectorise,
# integrate/pair_batch.hpp). -ffp-contract=off: no fused multiply-add, so a contact gives the
# same bits in the scalar code and in a vector clone that has FMA (AVX-512), and a build for this
# CPU (SANDGLASS_NATIVE) the same results as the portable one. None of the three changes a
# computed value: no reassociation, IEEE division and square root.
add_compile_options(-fno-math-errno -fno-trapping-math -ffp-contract=off)
if(SANDGLASS_NATIVE)
  add_compile_options(-march=native)
endif()

add_library(sandglass_warnings INTERFACE)
target_compile_options(sandglass_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${SANDGLASS_WERROR}>:-Werror>)
if(SANDGLASS_SANITIZE)
  target_compile_options(sandglass_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(sandglass_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(SANDGLASS_BUILD_FUZZ)
  # coverage feedback and sanitizers for everything the fuzz targets reach
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_subdirectory(src/sandglass)
add_subdirectory(apps/sandglass)

if(SANDGLASS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SANDGLASS_PYTHON_FOUND)
  add_subdirectory(python)  # after enable_testing(): its pytest suite is a test
endif()
if(SANDGLASS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SANDGLASS_BUILD_FUZZ OR SANDGLASS_BUILD_TESTS)
  add_subdirectory(fuzz)  # libFuzzer targets, or (in a test build) their corpus replayed as tests
endif()
