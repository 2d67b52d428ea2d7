cmake_minimum_required(VERSION 3.18)
project(bccvol VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# `make sanitize` (docs/DESIGN.md §tests-and-setup): the test suite under AddressSanitizer (leak detection
# included) and UndefinedBehaviorSanitizer, in its own build folder; any report stops the test.
option(BCCVOL_SANITIZE "build with -fsanitize=address,undefined (make sanitize)" OFF)
if(BCCVOL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# `make fuzz`: libFuzzer targets (tests/fuzz/), built with clang into their own folder; the
# normal gcc build is untouched. Everything is instrumented for coverage and ASan/UBSan.
option(BCCVOL_FUZZ "build the libFuzzer targets (clang; make fuzz)" OFF)
if(BCCVOL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BCCVOL_FUZZ needs clang++ (CMAKE_CXX_COMPILER=clang++; Debian clang and libfuzzer-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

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
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)  # the single-precision prefilter
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
find_package(Threads REQUIRED)
# NIfTI input through Debian's nifticlib (libnifti2-dev: libnifti2, which reads NIfTI-1 and -2,
# and its znzlib). Not through its NIFTIConfig.cmake: Debian 12's NIFTITargets.cmake names
# /usr/lib/libznz.so.3.0.0 (the library is under /usr/lib/x86_64-linux-gnu) and nifti_tool
# (not installed), so find_package(NIFTI) stops every configure with "does not exist".
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
add_library(bccvol_nifti INTERFACE)
target_include_directories(bccvol_nifti SYSTEM INTERFACE ${NIFTI_INCLUDE_DIR})
target_link_libraries(bccvol_nifti INTERFACE ${NIFTI2_LIBRARY} ${NIFTI_ZNZ_LIBRARY} ZLIB::ZLIB m)

configure_file(lib/version.h.in ${CMAKE_BINARY_DIR}/generated/bccvol_version.h @ONLY)

# One concept per folder; only lib/io includes OpenVDB, so the heavy headers are
# compiled in as few translation units as possible.
file(GLOB BCCVOL_LIB_SOURCES CONFIGURE_DEPENDS
  lib/lattice/*.cpp lib/kernels/*.cpp lib/functions/*.cpp lib/resample/*.cpp
  lib/prefilter/*.cpp lib/io/*.cpp lib/eval/*.cpp lib/render/*.cpp lib/util/*.cpp)
# lib/render/*_gl.cpp call GL: they belong to bccvol_gl (the GL section), never to bccvol_lib.
list(FILTER BCCVOL_LIB_SOURCES EXCLUDE REGEX "lib/render/[^/]*_gl\\.cpp$")
add_library(bccvol_lib STATIC ${BCCVOL_LIB_SOURCES})
set_target_properties(bccvol_lib PROPERTIES OUTPUT_NAME bccvol)
# Public headers under one prefix, <bccvol/lattice/volume.h>, so that another program (the
# Python module, a user's) includes them without colliding names: the build tree's
# include/bccvol is lib/ itself, and lib/ is not on the include path.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/include)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/include/bccvol SYMBOLIC)
target_include_directories(bccvol_lib PUBLIC ${CMAKE_BINARY_DIR}/include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(bccvol_lib PUBLIC OpenVDB::openvdb TBB::tbb ZLIB::ZLIB PNG::PNG
  PkgConfig::FFTW3 PkgConfig::FFTW3F PkgConfig::OPENEXR Threads::Threads)
# Threaded FFTW plans for the prefilter, double and single (Debian's libfftw3-dev ships
# libfftw3_threads and libfftw3f_threads).
find_library(FFTW3_THREADS_LIBRARY fftw3_threads REQUIRED)
find_library(FFTW3F_THREADS_LIBRARY fftw3f_threads REQUIRED)
target_link_libraries(bccvol_lib PUBLIC ${FFTW3_THREADS_LIBRARY} ${FFTW3F_THREADS_LIBRARY})
target_link_libraries(bccvol_lib PRIVATE bccvol_nifti)  # only lib/io/nifti.cpp includes nifticlib
# Position-independent: the Python module (python/) links the same library into a shared object.
set_target_properties(bccvol_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The guarded VDB reader's child (docs/DESIGN.md §files): OpenVDB parses untrusted files in this
# process, never in bccvol's. The library looks for it next to the running program, then here.
add_executable(bccvol-vdb-reader cli/vdb_reader/main.cpp)
target_link_libraries(bccvol-vdb-reader PRIVATE bccvol_lib)
target_link_options(bccvol-vdb-reader PRIVATE -Wl,--as-needed)  # OpenVDB's libraries only: a fast start
set_property(SOURCE lib/io/vdb_guard.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  BCCVOL_VDB_READER_BUILD_PATH="$<TARGET_FILE:bccvol-vdb-reader>")

file(GLOB BCCVOL_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(bccvol ${BCCVOL_CLI_SOURCES})
target_link_libraries(bccvol PRIVATE bccvol_lib)
add_dependencies(bccvol bccvol-vdb-reader)
if(TARGET CLI11::CLI11)
  target_link_libraries(bccvol PRIVATE CLI11::CLI11)
endif()

add_executable(bccvol-bench bench/bench_main.cpp)
target_link_libraries(bccvol-bench PRIVATE bccvol_lib)

# Run by hand (not by ctest): prefilter time and memory, results in docs/results/2026-12-19-prefilter.md.
add_executable(bccvol-bench-prefilter bench/bench_prefilter.cpp)
target_link_libraries(bccvol-bench-prefilter PRIVATE bccvol_lib)
add_executable(bccvol-float32-loss bench/float32_loss.cpp)  # float32 coefficient loss (scripts/stability.sh)
target_link_libraries(bccvol-float32-loss PRIVATE bccvol_lib)
# The C++ block path the Python module's reconstruct is compared with (scripts/bench_python.py).
add_executable(bccvol-bench-reconstruct bench/bench_reconstruct.cpp)
target_link_libraries(bccvol-bench-reconstruct PRIVATE bccvol_lib)
add_executable(bccvol-bench-quasi bench/bench_quasi.cpp)  # quasi vs FFT prefilter (scripts/stability.sh)
target_link_libraries(bccvol-bench-quasi PRIVATE bccvol_lib)
# The exact separable least squares on a scan (scripts/bench_splineops.py, make bench only).
add_executable(bccvol-bench-least-squares bench/bench_least_squares.cpp)
target_link_libraries(bccvol-bench-least-squares PRIVATE bccvol_lib)

# Tests: Debian's Catch2WithMain lacks benchmarking, so the suite has its own main.
enable_testing()
include(Catch)
file(GLOB BCCVOL_TEST_SOURCES CONFIGURE_DEPENDS tests/test_*.cpp)
add_executable(bccvol-tests tests/main.cpp ${BCCVOL_TEST_SOURCES})
target_link_libraries(bccvol-tests PRIVATE bccvol_lib Catch2::Catch2 bccvol_nifti)  # test_nifti writes with nifticlib
target_compile_definitions(bccvol-tests PRIVATE
  BCCVOL_BINARY="$<TARGET_FILE:bccvol>"
  BCCVOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(BCCVOL_SANITIZE)
  # The test code itself (Catch2's macros, no hot loops: those are in bccvol_lib, at -O2) at
  # -O1 with line tables only, to shorten the sanitized build (not measured against -O2 -g);
  # reports keep their lines.
  target_compile_options(bccvol-tests PRIVATE -O1 -g1)
endif()
# The CLI and script tests run them (scripts.reproduce runs bccvol-bench and, through
# scan_filters.py, bccvol-bench-least-squares).
add_dependencies(bccvol-tests bccvol bccvol-bench bccvol-float32-loss bccvol-bench-quasi bccvol-bench-least-squares
  bccvol-vdb-reader)
# A GL test that could make no context WARNs "skipped on --gl ..." (tests/gl_helpers.h):
# ctest then reports it skipped, never passed.
catch_discover_tests(bccvol-tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "skipped on --gl"
  # No user wisdom (docs/DESIGN.md §prefilter): every run plans as on a fresh machine.
  ENVIRONMENT "XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")
add_test(NAME scripts.table4 COMMAND ${CMAKE_SOURCE_DIR}/tests/test_table4.sh $<TARGET_FILE_DIR:bccvol> ${CMAKE_SOURCE_DIR})
add_test(NAME scripts.table4b COMMAND ${CMAKE_SOURCE_DIR}/tests/test_table4b.sh $<TARGET_FILE_DIR:bccvol> ${CMAKE_SOURCE_DIR})
add_test(NAME build.test_names COMMAND ${CMAKE_SOURCE_DIR}/tests/test_names.sh $<TARGET_FILE:bccvol-tests>)
add_test(NAME build.configure_clean COMMAND ${CMAKE_SOURCE_DIR}/tests/test_configure_clean.sh ${CMAKE_SOURCE_DIR})
add_test(NAME scripts.stability COMMAND ${CMAKE_SOURCE_DIR}/tests/test_stability.sh $<TARGET_FILE_DIR:bccvol> ${CMAKE_SOURCE_DIR})
add_test(NAME scripts.equal_error COMMAND ${CMAKE_SOURCE_DIR}/tests/test_equal_error.py)
add_test(NAME docs.design_refs COMMAND ${CMAKE_SOURCE_DIR}/tests/test_design_refs.sh ${CMAKE_SOURCE_DIR})
# The kernel table in docs/DESIGN.md §kernels against the registry (bccvol kernels --json).
add_test(NAME docs.kernel_table COMMAND ${CMAKE_SOURCE_DIR}/tests/test_kernel_table.py $<TARGET_FILE:bccvol> ${CMAKE_SOURCE_DIR})
# Interop (issue 10): files bccvol writes, read by vdb_print, teem-unu and exrheader; Teem's
# NRRDs read by bccvol. Skipped (77) only when the tool is missing (make deps installs it) or,
# for exrheader, when no GL context can be made.
foreach(check vdb_print unu unu_bcc exrheader teem_nrrd)
  add_test(NAME interop.${check} COMMAND ${CMAKE_SOURCE_DIR}/tests/test_interop.py $<TARGET_FILE_DIR:bccvol> ${check})
  set_tests_properties(interop.${check} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# ---- Python: the module `bccvol` (python/, docs/DESIGN.md §python) and its pytest suite --------
# Debian's interpreter (its numpy, pytest, nibabel), not one earlier on PATH (pyenv).
if(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for and tested with")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
add_subdirectory(python)
add_test(NAME python.module COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
         ${CMAKE_SOURCE_DIR}/tests/test_python.py)
set_tests_properties(python.module PROPERTIES ENVIRONMENT
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BCCVOL_BINARY=$<TARGET_FILE:bccvol>;XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")
# The world frame round trip (issue 20): NIfTI and NRRD scans -> BCC -> resample --like, read
# back by nibabel (python3-nibabel) and teem-unu. Debian's python, which has nibabel and numpy.
foreach(check nifti_sform nifti_qform nrrd_ras nrrd_lps)
  add_test(NAME world_frame.${check} COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/test_world_frame.py $<TARGET_FILE_DIR:bccvol> ${check})
  set_tests_properties(world_frame.${check} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# ---- GL: lib/gl, shaders/ (docs/DESIGN.md §render) --------------------------------------------
# Every GL call goes through a glad loader generated at build time by Debian's python3-glad
# (--reproducible: from the Khronos XML it ships, no network); libEGL and libOSMesa are
# dlopen'ed, so no GL library is linked. shaders/*.glsl are embedded as string literals.
enable_language(C)
find_program(BCCVOL_GLAD_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(BCCVOL_GLAD_PYTHON python3)
execute_process(COMMAND ${BCCVOL_GLAD_PYTHON} -c "import glad" RESULT_VARIABLE BCCVOL_GLAD_MISSING
  OUTPUT_QUIET ERROR_QUIET)
if(BCCVOL_GLAD_MISSING)
  message(FATAL_ERROR "${BCCVOL_GLAD_PYTHON} cannot import glad: install python3-glad (make deps)")
endif()
set(BCCVOL_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${BCCVOL_GLAD_DIR}/src/gl.c ${BCCVOL_GLAD_DIR}/include/glad/gl.h
  COMMAND ${BCCVOL_GLAD_PYTHON} -m glad --quiet --reproducible --api gl:core=4.5 --extensions=
          --out-path ${BCCVOL_GLAD_DIR} c
  COMMENT "Generating the glad loader (GL 4.5 core)" VERBATIM)
file(GLOB BCCVOL_SHADERS CONFIGURE_DEPENDS shaders/*.glsl)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${CMAKE_SOURCE_DIR}/shaders
          -DOUT=${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp -P ${CMAKE_SOURCE_DIR}/lib/gl/embed_shaders.cmake
  DEPENDS ${BCCVOL_SHADERS} ${CMAKE_SOURCE_DIR}/lib/gl/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl" VERBATIM)
file(GLOB BCCVOL_GL_SOURCES CONFIGURE_DEPENDS lib/gl/*.cpp lib/render/*_gl.cpp)
add_library(bccvol_gl STATIC ${BCCVOL_GL_SOURCES} ${BCCVOL_GLAD_DIR}/src/gl.c
  ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
set_source_files_properties(${BCCVOL_GLAD_DIR}/src/gl.c PROPERTIES COMPILE_OPTIONS -w)
target_include_directories(bccvol_gl PUBLIC ${BCCVOL_GLAD_DIR}/include)
target_link_libraries(bccvol_gl PUBLIC bccvol_lib PRIVATE ${CMAKE_DL_LIBS})
target_link_libraries(bccvol PRIVATE bccvol_gl)
target_link_libraries(bccvol-tests PRIVATE bccvol_gl)
# The render tables end to end on a small image (table1.sh fails where a shader's fetch count
# differs from the registry's); without a GL context they exit 77, which ctest shows skipped.
foreach(table table1 table2)
  add_test(NAME scripts.${table} COMMAND ${CMAKE_SOURCE_DIR}/scripts/${table}.sh --quick --quiet
           --build $<TARGET_FILE_DIR:bccvol> --out ${CMAKE_BINARY_DIR}/scripts-${table})
  set_tests_properties(scripts.${table} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
# make tables --quick end to end (issue 5): report links, quick-mode flag, numbers from runs.
add_test(NAME scripts.reproduce COMMAND ${CMAKE_SOURCE_DIR}/tests/test_reproduce.sh $<TARGET_FILE_DIR:bccvol> ${CMAKE_SOURCE_DIR})
set_tests_properties(scripts.reproduce PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# ---- end GL ------------------------------------------------------------------------------

# ---- fuzzing: tests/fuzz/fuzz_*.cpp, one libFuzzer program each (make fuzz) --------------
if(BCCVOL_FUZZ)
  foreach(target nrrd raw nifti vdb tf options wisdom)
    add_executable(bccvol-fuzz-${target} tests/fuzz/fuzz_${target}.cpp)
    target_link_libraries(bccvol-fuzz-${target} PRIVATE bccvol_lib)
    target_link_options(bccvol-fuzz-${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
