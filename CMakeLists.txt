cmake_minimum_required(VERSION 3.25)
project(cardan VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(CARDAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CARDAN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# OFF builds everything that does not draw: simulate, sweep, merge, bench (without --plot), hash,
# info, slurm, and their tests; no GL library is looked for. CI builds this way once too.
option(CARDAN_WITH_GL "Build the renderer and the figures (needs EGL or OSMesa)" ON)

# Flags every cardan target shares. No -march=native and no FMA contraction, so that
# results do not depend on the CPU the tool was built on.
add_library(cardan_options INTERFACE)
target_compile_options(cardan_options INTERFACE -ffp-contract=off -Wall -Wextra -Wpedantic)
if(CARDAN_SANITIZE)
  target_compile_options(cardan_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(cardan_options INTERFACE -fsanitize=address,undefined)
endif()

# The width-4 lanes of ensembles (docs/ensembles.md): a few units compiled with -mavx2 (which does
# not enable FMA; -ffp-contract=off stays), called only on CPUs that have AVX2. The rest of the
# build keeps the baseline instruction set.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx2 CARDAN_COMPILER_HAS_AVX2)
if(CARDAN_COMPILER_HAS_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(CARDAN_AVX2_LANES ON)
else()
  set(CARDAN_AVX2_LANES OFF)
endif()
set(CARDAN_AVX2_OPTIONS -mavx2)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

if(CARDAN_WITH_GL)
  # The GL context's platform APIs (src/gl/context.hpp): whichever of EGL and OSMesa is installed
  # (both on Debian 12; Mesa 25.1 removed OSMesa); at least one. CARDAN_WITH_* = OFF leaves one out.
  option(CARDAN_WITH_EGL "Build the EGL backend of the GL context when libEGL is found" ON)
  option(CARDAN_WITH_OSMESA "Build the OSMesa backend of the GL context when OSMesa is found" ON)
  set(CARDAN_HAVE_EGL OFF)
  set(CARDAN_HAVE_OSMESA OFF)
  if(CARDAN_WITH_EGL)
    pkg_check_modules(EGL IMPORTED_TARGET egl)
    if(EGL_FOUND)
      set(CARDAN_HAVE_EGL ON)
    endif()
  endif()
  if(CARDAN_WITH_OSMESA)
    pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
    if(OSMESA_FOUND)
      set(CARDAN_HAVE_OSMESA ON)
    endif()
  endif()
  if(NOT CARDAN_HAVE_EGL AND NOT CARDAN_HAVE_OSMESA)
    message(FATAL_ERROR "cardan draws through EGL or OSMesa and found neither (pkg-config egl, osmesa): "
                        "install libegl-dev with libegl-mesa0 and libgl1-mesa-dri (EGL), or libosmesa6-dev (OSMesa)")
  endif()
  find_path(CARDAN_GLCOREARB_DIR GL/glcorearb.h)
  if(NOT CARDAN_GLCOREARB_DIR)
    message(FATAL_ERROR "GL/glcorearb.h not found: install libgl-dev")
  endif()
  # The backends compiled in, in the order auto tries them; the GL tests run once with each.
  set(CARDAN_GL_BACKENDS)
  if(CARDAN_HAVE_EGL)
    list(APPEND CARDAN_GL_BACKENDS egl)
  endif()
  if(CARDAN_HAVE_OSMESA)
    list(APPEND CARDAN_GL_BACKENDS osmesa)
  endif()
  message(STATUS "GL context backends: ${CARDAN_GL_BACKENDS}")
else()
  message(STATUS "CARDAN_WITH_GL=OFF: no renderer, no figures")
endif()

add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()
