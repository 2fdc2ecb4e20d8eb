cmake_minimum_required(VERSION 3.20)
project(moldfill VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MOLDFILL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra)
if(MOLDFILL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(GTest REQUIRED)

# Sequential MUMPS (Debian libmumps-seq-dev). Its include directory carries the MPI stub mpi.h
# and must come before any MPI include directory.
find_path(MUMPS_SEQ_INCLUDE mpi.h PATHS /usr/include/mumps_seq REQUIRED NO_DEFAULT_PATH)
find_library(DMUMPS_SEQ dmumps_seq REQUIRED)
find_library(MUMPS_COMMON_SEQ mumps_common_seq REQUIRED)
find_library(MPISEQ mpiseq_seq REQUIRED)
find_library(UMFPACK umfpack REQUIRED)
find_path(SUITESPARSE_INCLUDE umfpack.h PATHS /usr/include/suitesparse REQUIRED)
# OpenBLAS linked directly so that its kernels win over the reference BLAS for MUMPS' frontal work.
find_library(BLAS_LIB openblas REQUIRED)

# Git commit for summary.json
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE MOLDFILL_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MOLDFILL_GIT_COMMIT)
  set(MOLDFILL_GIT_COMMIT "unknown")
endif()
configure_file(src/version.h.in ${CMAKE_BINARY_DIR}/generated/moldfill/version.h @ONLY)

file(GLOB_RECURSE LIB_SOURCES CONFIGURE_DEPENDS src/*/*.cpp)
list(FILTER LIB_SOURCES EXCLUDE REGEX "src/app/main.cpp$")
add_library(moldfill_lib STATIC ${LIB_SOURCES})
target_include_directories(moldfill_lib PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_include_directories(moldfill_lib SYSTEM PRIVATE ${MUMPS_SEQ_INCLUDE} ${SUITESPARSE_INCLUDE})
target_compile_definitions(moldfill_lib PUBLIC MOLDFILL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(moldfill_lib PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt CLI11::CLI11
                      nlohmann_json::nlohmann_json PkgConfig::CAIRO
                      PRIVATE ${DMUMPS_SEQ} ${MUMPS_COMMON_SEQ} ${MPISEQ} ${UMFPACK} ${BLAS_LIB})

add_executable(moldfill src/app/main.cpp)
target_link_libraries(moldfill PRIVATE moldfill_lib)

enable_testing()
include(GoogleTest)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/unit/*.cpp tests/verification/*.cpp)
add_executable(moldfill_tests ${TEST_SOURCES})
target_link_libraries(moldfill_tests PRIVATE moldfill_lib GTest::gtest_main)
target_compile_definitions(moldfill_tests PRIVATE MOLDFILL_BINARY="$<TARGET_FILE:moldfill>")
add_dependencies(moldfill_tests moldfill)
gtest_discover_tests(moldfill_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
