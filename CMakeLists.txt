cmake_minimum_required(VERSION 3.20)
project(swarm LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# -march=native makes the binary fast on the machine that built it and possibly illegal elsewhere;
# wheels meant to be copied to other machines are built with -DSWARM_PORTABLE=ON.
option(SWARM_PORTABLE "Build portable binaries (no -march=native)" OFF)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(NOT SWARM_PORTABLE)
    # GCC vectorizes loops 256 bits wide on AVX-512 machines unless told otherwise; the motion models'
    # packs of 8 doubles (cpp/src/plugins/motion/lanes.h) then take two instructions per operation.
    add_compile_options(-march=native -mprefer-vector-width=512)
  endif()
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ccd REQUIRED)
find_package(fcl REQUIRED)

# The engine: a static library with no Python dependency.
file(GLOB_RECURSE SWARM_ENGINE_SOURCES CONFIGURE_DEPENDS cpp/src/*.cc)
add_library(swarm_engine STATIC ${SWARM_ENGINE_SOURCES})
# sensing.cc computes neighbour distances both scalar (cell walks) and on vectors (packed scans); without
# contraction into FMAs both round the same way, so the two give the same neighbours to the bit.
set_source_files_properties(cpp/src/engine/sensing.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The policy stage's kernel sums each output in a fixed order with one fused multiply-add per term
# (swarm/dense.h); contraction is asked for explicitly rather than left to the language mode's default.
set_source_files_properties(cpp/src/engine/dense.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
# The bf16 kernels (issue #21) carry their instruction sets as function attributes (target("amx-tile,...")),
# chosen at run time from CPUID, so the file needs no -m flags and builds for any x86-64 target;
# -Wno-psabi: passing 512-bit vectors between those functions and the baseline's is intended.
set_source_files_properties(cpp/src/engine/dense_bf16.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-Wno-psabi")
# The int8 kernels (issue #30) likewise carry AVX2 and VNNI as function attributes; their fp32 epilogue
# shares dense.cc's contraction so that tanh is computed as in the fp32 kernel.
set_source_files_properties(cpp/src/engine/dense_int8.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-Wno-psabi")
target_include_directories(swarm_engine PUBLIC cpp/include PRIVATE cpp/src)
# Nothing outside the extension calls the engine: hidden symbols make its calls direct (no PLT) and let
# the compiler inline and specialize across them.
set_target_properties(swarm_engine PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(swarm_engine PUBLIC Eigen3::Eigen fcl ccd)

# The Python extension: the only code that includes pybind11.
if(SKBUILD)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB SWARM_BINDING_SOURCES CONFIGURE_DEPENDS cpp/bindings/*.cc)
  pybind11_add_module(_core ${SWARM_BINDING_SOURCES})
  target_include_directories(_core PRIVATE cpp/src)
  target_link_libraries(_core PRIVATE swarm_engine)
  install(TARGETS _core DESTINATION swarm_evolve)
  # The missions ship inside the package (swarm_evolve/missions) so `swarm-run base_attack` works from any
  # folder; missions/ at the top level stays their one source, the files users read and edit.
  install(DIRECTORY missions/ DESTINATION swarm_evolve/missions FILES_MATCHING PATTERN "*.xml" PATTERN "*.yaml")
  # The commit this package was built from, so a trained policy names the code that trained it wherever
  # the trainer runs (scikit-build-core configures on every build, so this stays current).
  include(cpp/cmake/build_commit.cmake)
  swarm_build_commit(SWARM_BUILD_COMMIT)
  configure_file(cpp/cmake/build_info.py.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.py @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/build_info.py DESTINATION swarm_evolve)
endif()
