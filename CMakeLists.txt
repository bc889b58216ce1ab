cmake_minimum_required(VERSION 3.25)
project(ugmcalib LANGUAGES CXX)

# A scientific tool is run far more often than it is debugged: Release unless asked otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

# Checks, not the default build (neither runs in CI's time budget; README says how to run them).
# UGM_SANITIZE: every target with AddressSanitizer and UndefinedBehaviorSanitizer, for the tests.
# UGM_FUZZ (clang): the libFuzzer target of the data readers, bench/fuzz; scripts/fuzz.sh runs it.
option(UGM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UGM_FUZZ "Build the libFuzzer target of the experiment loader (needs clang)" OFF)
if(UGM_SANITIZE OR UGM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(UGM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer in every library it calls
endif()

# Every dependency is a Debian 12 package installed by scripts/setup.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Catch2 2 REQUIRED)
# Studies spread over MPI ranks under mpirun: built where MPI is found unless UGM_MPI is OFF; a
# build without it runs every study in one process, as before.
option(UGM_MPI "Spread studies over MPI ranks when started by mpirun (needs libopenmpi-dev)" ON)
if(UGM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
set(UGM_WITH_MPI OFF)
if(UGM_MPI AND MPI_CXX_FOUND)
  set(UGM_WITH_MPI ON)
  message(STATUS "ugmcalib: MPI found, studies spread over mpirun's ranks (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "ugmcalib: built without MPI (UGM_MPI=${UGM_MPI}, MPI found: ${MPI_CXX_FOUND})")
endif()

# git describe is taken at build time (not configure time), so --version names the commit built.
add_custom_target(ugmcalib_version_stamp ALL
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/build_version.cpp
          -P ${CMAKE_SOURCE_DIR}/cmake/write_build_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_version.cpp
  COMMENT "Stamping git describe into the build")

enable_testing()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(calib)
add_subdirectory(apps)
add_subdirectory(tests)
add_subdirectory(bench)
