cmake_minimum_required(VERSION 3.18)
project(bccvol VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# Every dependency comes from a Debian 12 package (see `make deps`).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
find_package(TBB REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
find_package(Threads REQUIRED)

configure_file(lib/version.h.in ${CMAKE_BINARY_DIR}/generated/bccvol_version.h @ONLY)

# One concept per folder; only lib/io includes OpenVDB, so the heavy headers are
# compiled in as few translation units as possible.
file(GLOB BCCVOL_LIB_SOURCES CONFIGURE_DEPENDS
  lib/lattice/*.cpp lib/kernels/*.cpp lib/functions/*.cpp lib/resample/*.cpp
  lib/prefilter/*.cpp lib/io/*.cpp lib/eval/*.cpp lib/render/*.cpp lib/util/*.cpp)
add_library(bccvol_lib STATIC ${BCCVOL_LIB_SOURCES})
set_target_properties(bccvol_lib PROPERTIES OUTPUT_NAME bccvol)
target_include_directories(bccvol_lib PUBLIC ${CMAKE_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(bccvol_lib PUBLIC OpenVDB::openvdb TBB::tbb ZLIB::ZLIB PNG::PNG
  PkgConfig::FFTW3 PkgConfig::OPENEXR Threads::Threads)
# Threaded FFTW plans for the prefilter (Debian's libfftw3-dev ships libfftw3_threads).
find_library(FFTW3_THREADS_LIBRARY fftw3_threads REQUIRED)
target_link_libraries(bccvol_lib PUBLIC ${FFTW3_THREADS_LIBRARY})

file(GLOB BCCVOL_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(bccvol ${BCCVOL_CLI_SOURCES})
target_link_libraries(bccvol PRIVATE bccvol_lib)
if(TARGET CLI11::CLI11)
  target_link_libraries(bccvol PRIVATE CLI11::CLI11)
endif()

add_executable(bccvol-bench bench/bench_main.cpp)
target_link_libraries(bccvol-bench PRIVATE bccvol_lib)

# Run by hand (not by ctest): prefilter time and memory, results in bench/bench_prefilter.md.
add_executable(bccvol-bench-prefilter bench/bench_prefilter.cpp)
target_link_libraries(bccvol-bench-prefilter PRIVATE bccvol_lib)

# Tests: Debian's Catch2WithMain lacks benchmarking, so the suite has its own main.
enable_testing()
include(Catch)
file(GLOB BCCVOL_TEST_SOURCES CONFIGURE_DEPENDS tests/test_*.cpp)
add_executable(bccvol-tests tests/main.cpp ${BCCVOL_TEST_SOURCES})
target_link_libraries(bccvol-tests PRIVATE bccvol_lib Catch2::Catch2)
target_compile_definitions(bccvol-tests PRIVATE
  BCCVOL_BINARY="$<TARGET_FILE:bccvol>"
  BCCVOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bccvol-tests bccvol)
catch_discover_tests(bccvol-tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
add_test(NAME scripts.table4 COMMAND ${CMAKE_SOURCE_DIR}/tests/test_table4.sh $<TARGET_FILE_DIR:bccvol> ${CMAKE_SOURCE_DIR})
