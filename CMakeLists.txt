cmake_minimum_required(VERSION 3.16)
project(DeformableMedialAxis VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver's speed targets are Release numbers.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(DMAT_BUILD_TESTING "Build the GoogleTest suites and register them with ctest" ON)
option(DMAT_SANITIZE "Build with -fsanitize=address,undefined" OFF)

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wpedantic)
  if(DMAT_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

# Where the shared third-party data lives (tests skip when it is absent).
set(DMAT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Folder with the third-party animated meshes (horse-gallop, cat-poses, medial)")

add_subdirectory(Solver)

if(DMAT_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()
