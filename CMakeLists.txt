cmake_minimum_required(VERSION 3.18)
project(wvbi VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WVBI_WERROR "Treat warnings as errors (CI)" OFF)
option(WVBI_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(WVBI_BUILD_TESTS "Build the tests" ON)
option(WVBI_SUMO "SUMO traffic through libsumo and libtraci (Debian package sumo)" ON)
option(WVBI_MPI "Sweeps over MPI ranks (Debian packages libopenmpi-dev openmpi-bin)" ON)
option(WVBI_OPENMP "OpenMP threads in sweeps" ON)
option(WVBI_FUZZ "libFuzzer harnesses of the parsers (clang; tests/fuzz/README.md)" OFF)

include(GNUInstallDirs)

add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wall> $<$<COMPILE_LANGUAGE:C>:-Wextra> $<$<COMPILE_LANGUAGE:C>:-Wpedantic>)
if(NOT WVBI_OPENMP)
  add_compile_options($<$<COMPILE_LANGUAGE:C>:-Wno-unknown-pragmas>)
endif()
if(WVBI_WERROR)
  add_compile_options(-Werror)
endif()
if(WVBI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(WVBI_FUZZ)
  # Coverage for libFuzzer in every object; only the harnesses link its main.
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "wvbi: WVBI_FUZZ needs clang (Debian packages 'clang' and 'libclang-rt-14-dev'): "
                        "configure with -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# The data (vehicle files, comfort curves, plot templates) is found at run time
# from where the program or library is (docs/design.md): relative paths only.
file(RELATIVE_PATH WVBI_DATA_FROM_BIN "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_DATADIR}/wvbi")
file(RELATIVE_PATH WVBI_DATA_FROM_LIB "/p/${CMAKE_INSTALL_LIBDIR}" "/p/${CMAKE_INSTALL_DATADIR}/wvbi")
add_compile_definitions(_XOPEN_SOURCE=700 WVBI_VERSION="${PROJECT_VERSION}")
# The build tree finds it as an installed tree would: <build>/share/wvbi.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data ${PROJECT_BINARY_DIR}/share/wvbi SYMBOLIC)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WvbiDeps)

# The modules are folders of one library, each with its public header in
# include/wvbi/. Its objects are built once and make both the static library
# (the wvbi program, tests and benchmarks, which reach internal functions) and
# the installed shared library, which exports only the WVBI_API functions.
file(GLOB WVBI_SRC src/core/*.c src/io/*.c src/scenario/*.c src/stats/*.c src/bridge/*.c src/pavement/*.c
     src/wind/*.c src/vehicle/*.c src/aero/*.c src/adapt/*.c src/engine/*.c src/traffic/*.c src/assess/*.c
     src/study/*.c src/results/*.c src/sweep/*.c)
list(FILTER WVBI_SRC EXCLUDE REGEX "/sweep/mpi\\.c$")
add_library(wvbi_obj OBJECT ${WVBI_SRC})
set_target_properties(wvbi_obj PROPERTIES C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
target_include_directories(wvbi_obj PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> PRIVATE src)
target_compile_definitions(wvbi_obj PRIVATE WVBI_DATA_FROM_BIN="${WVBI_DATA_FROM_BIN}"
                                            WVBI_DATA_FROM_LIB="${WVBI_DATA_FROM_LIB}")
target_link_libraries(wvbi_obj PUBLIC wvbi::lapacke wvbi::openblas wvbi::fftw3 wvbi::cyaml wvbi::yaml wvbi::csv m)

# SUMO (Debian package sumo): the extern "C" shim compiled against libsumo and libtraci.
# The libraries and headers are found directly: SUMO's CMake package config lives in
# sumo-tools (a Recommends of sumo that a --no-install-recommends install skips).
set(WVBI_SHIMS)
if(WVBI_SUMO)
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17)
  wvbi_require_lib(libsumocpp libsumo/libsumo.h sumocpp sumo)
  wvbi_require_lib(libtracicpp libsumo/libtraci.h tracicpp sumo)
  add_library(wvbi_sumo_libsumo OBJECT src/traffic/sumo_shim.cpp)
  target_link_libraries(wvbi_sumo_libsumo PUBLIC wvbi::libsumocpp)
  add_library(wvbi_sumo_libtraci OBJECT src/traffic/sumo_shim.cpp)
  target_compile_definitions(wvbi_sumo_libtraci PRIVATE WVBI_TRACI)
  target_link_libraries(wvbi_sumo_libtraci PUBLIC wvbi::libtracicpp)
  foreach(t wvbi_sumo_libsumo wvbi_sumo_libtraci)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/include) # wvbi/core.h: messages
    set_target_properties(${t} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                          POSITION_INDEPENDENT_CODE ON)
  endforeach()
  target_compile_definitions(wvbi_obj PUBLIC WVBI_SUMO)
  set(WVBI_SHIMS wvbi_sumo_libsumo wvbi_sumo_libtraci)
endif()

# Sweeps: OpenMP threads and OpenMPI.
if(WVBI_OPENMP)
  find_package(OpenMP COMPONENTS C)
  if(NOT OpenMP_C_FOUND)
    message(FATAL_ERROR "wvbi: OpenMP (libgomp) not found. Install the Debian package 'gcc' "
                        "(scripts/install-deps.sh does it), or configure with -DWVBI_OPENMP=OFF.")
  endif()
  target_link_libraries(wvbi_obj PUBLIC OpenMP::OpenMP_C)
endif()
if(WVBI_MPI)
  find_package(MPI COMPONENTS C)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "wvbi: MPI not found. Install the Debian packages 'libopenmpi-dev openmpi-bin' "
                        "(scripts/install-deps.sh does it), or configure with -DWVBI_MPI=OFF.")
  endif()
  target_sources(wvbi_obj PRIVATE src/sweep/mpi.c)
  target_link_libraries(wvbi_obj PUBLIC MPI::MPI_C)
  target_compile_definitions(wvbi_obj PUBLIC WVBI_MPI)
endif()

# The static library: everything the program, tests and benchmarks link.
add_library(wvbi_lib STATIC)
target_link_libraries(wvbi_lib PUBLIC wvbi_obj ${WVBI_SHIMS})
set_target_properties(wvbi_lib PROPERTIES OUTPUT_NAME wvbi)

# The shared library: libwvbi.so.<SOVERSION>, the API of include/wvbi/ and wvbi_version().
add_library(wvbi_shared SHARED)
target_link_libraries(wvbi_shared PRIVATE wvbi_obj ${WVBI_SHIMS})
target_include_directories(wvbi_shared INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(wvbi_shared PROPERTIES OUTPUT_NAME wvbi VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                             EXPORT_NAME wvbi)
target_link_options(wvbi_shared PRIVATE -Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/wvbi.map -Wl,--no-undefined)
set_target_properties(wvbi_shared PROPERTIES LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/wvbi.map)

file(GLOB WVBI_CLI_SRC src/cli/*.c)
add_executable(wvbi ${WVBI_CLI_SRC})
target_include_directories(wvbi PRIVATE src)
target_link_libraries(wvbi PRIVATE wvbi_lib)

# CalculiX eigen output -> the frequencies.csv/shapes.csv pair (docs/formats.md).
add_executable(wvbi-ccx-modes tools/ccx_modes.c)
target_link_libraries(wvbi-ccx-modes PRIVATE wvbi_lib)

if(WVBI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WVBI_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(WvbiInstall)

# Benchmarks (not tests): build/bench_<name>.
file(GLOB WVBI_BENCH_SRC bench/bench_*.c)
if(NOT WVBI_SUMO) # bench_traffic times the SUMO shim
  list(FILTER WVBI_BENCH_SRC EXCLUDE REGEX "/bench_traffic\\.c$")
endif()
foreach(src ${WVBI_BENCH_SRC})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE wvbi_lib)
  target_include_directories(${name} PRIVATE src) # bench_traffic times the SUMO shim itself
endforeach()
