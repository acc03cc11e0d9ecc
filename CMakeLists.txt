cmake_minimum_required(VERSION 3.18)
project(robodyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# compile_commands.json: tests/check_odr.py reads each object's flags from it
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROBODYN_BUILD_PYTHON "Build the Python module robodyn._core" OFF)
option(ROBODYN_BUILD_TESTS "Build the C++ tests" ON)
option(ROBODYN_BUILD_BENCH "Build the robodyn_bench microbenchmark" ON)

# cmeel packages (pip) install their CMake configs under <site-packages>/cmeel.prefix
if(DEFINED ENV{ROBODYN_CMEEL_PREFIX})
  list(APPEND CMAKE_PREFIX_PATH "$ENV{ROBODYN_CMEEL_PREFIX}")
endif()
# a Python build (pip, isolated or not) looks in every site-packages of its interpreter
if(ROBODYN_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import os, sys; print(';'.join(p for p in (os.path.join(s, 'cmeel.prefix') for s in sys.path if s) if os.path.isdir(p)))"
    OUTPUT_VARIABLE ROBODYN_SITE_CMEEL_PREFIXES OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  list(APPEND CMAKE_PREFIX_PATH ${ROBODYN_SITE_CMEEL_PREFIXES})
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(urdfdom_headers REQUIRED)
find_package(console_bridge REQUIRED)

include(GNUInstallDirs)

# where things go: a plain install, or inside the Python package (a wheel)
if(ROBODYN_BUILD_PYTHON)
  set(ROBODYN_PKG_DIR "robodyn")
  set(ROBODYN_LIB_DIR "${ROBODYN_PKG_DIR}/lib")
  set(ROBODYN_BIN_DIR "${ROBODYN_PKG_DIR}/bin")
  set(ROBODYN_INCLUDE_DIR "${ROBODYN_PKG_DIR}/include")
  set(ROBODYN_CMAKE_DIR "${ROBODYN_LIB_DIR}/cmake/robodyn")
else()
  set(ROBODYN_LIB_DIR "${CMAKE_INSTALL_LIBDIR}")
  set(ROBODYN_BIN_DIR "${CMAKE_INSTALL_BINDIR}")
  set(ROBODYN_INCLUDE_DIR "${CMAKE_INSTALL_INCLUDEDIR}")
  set(ROBODYN_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/robodyn")
endif()

# ---- the C++ library ----
add_library(robodyn SHARED
  cpp/src/spatial.cpp
  cpp/src/trig.cpp
  cpp/src/tree_coordinates.cpp
  cpp/src/model.cpp
  cpp/src/configuration.cpp
  cpp/src/data.cpp
  cpp/src/crba_frames.cpp
  cpp/src/kinematics.cpp
  cpp/src/rnea.cpp
  cpp/src/crba.cpp
  cpp/src/aba.cpp
  cpp/src/energy.cpp
  cpp/src/friction.cpp
  cpp/src/rotors.cpp
  cpp/src/elastic.cpp
  cpp/src/stiction.cpp
  cpp/src/momentum.cpp
  cpp/src/integrators.cpp
  cpp/src/controllers.cpp
  cpp/src/simulate.cpp
  cpp/src/coriolis.cpp
  cpp/src/regressor.cpp
  cpp/src/closed_chain.cpp
  cpp/src/derivatives.cpp
  cpp/src/task_space.cpp
  cpp/src/centroidal.cpp
  cpp/src/dh.cpp
  cpp/src/urdf.cpp
  cpp/src/urdf_export.cpp
  cpp/src/serialization.cpp
)
add_library(robodyn::robodyn ALIAS robodyn)
target_include_directories(robodyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${ROBODYN_INCLUDE_DIR}>)
target_link_libraries(robodyn PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge)
set_target_properties(robodyn PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_compile_options(robodyn PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(robodyn PRIVATE -Wl,--no-undefined)
endif()

# The recursive algorithms work on 3- and 6-vectors, where Eigen's two-wide packets split a
# vector differently for stores and loads and store-to-load forwarding fails: compiled
# scalar, RNEA runs ~18 % faster (docs/architecture.md, "Scalar Eigen"). These files keep the
# alignment that Eigen picks for everything else, so the layout of every type is unchanged, and
# their inline functions live in the namespace robodyn::scalar (ROBODYN_FLAVOUR,
# robodyn/flavour.hpp), so that none is compiled both ways under one name (tests/check_odr.py).
set(CMAKE_TRY_COMPILE_CONFIGURATION ${CMAKE_BUILD_TYPE})
try_run(ROBODYN_ALIGN_RUN ROBODYN_ALIGN_COMPILE "${CMAKE_CURRENT_BINARY_DIR}/eigen_alignment"
  "${CMAKE_CURRENT_SOURCE_DIR}/cmake/eigen_alignment.cpp"
  LINK_LIBRARIES Eigen3::Eigen RUN_OUTPUT_VARIABLE ROBODYN_EIGEN_ALIGNMENT)
if(ROBODYN_ALIGN_COMPILE AND ROBODYN_ALIGN_RUN EQUAL 0)
  list(GET ROBODYN_EIGEN_ALIGNMENT 0 ROBODYN_STATIC_ALIGN)
  list(GET ROBODYN_EIGEN_ALIGNMENT 1 ROBODYN_HEAP_ALIGN)
  set_source_files_properties(cpp/src/spatial.cpp cpp/src/rnea.cpp cpp/src/crba.cpp cpp/src/energy.cpp
    PROPERTIES COMPILE_DEFINITIONS
    "EIGEN_DONT_VECTORIZE;EIGEN_MAX_STATIC_ALIGN_BYTES=${ROBODYN_STATIC_ALIGN};EIGEN_MAX_ALIGN_BYTES=${ROBODYN_HEAP_ALIGN};ROBODYN_FLAVOUR=scalar")
else()
  message(STATUS "robodyn: Eigen's alignment unknown (cross-compiling?): every file vectorized")
endif()

# sin and cos of all joint angles in one loop that GCC evaluates with glibc's libmvec, two angles
# per call (docs/architecture.md, "CRBA"); the loop holds no other arithmetic
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-O3 -ffast-math")
check_cxx_source_compiles("
  #include <cmath>
  double x[8], s[8], c[8];
  int main() { for (int i = 0; i < 8; ++i) { s[i] = std::sin(x[i]); c[i] = std::cos(x[i]); } return s[3] > c[5]; }"
  ROBODYN_FAST_MATH_LINKS)
unset(CMAKE_REQUIRED_FLAGS)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND ROBODYN_FAST_MATH_LINKS)
  set_source_files_properties(cpp/src/trig.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math"
    COMPILE_DEFINITIONS "ROBODYN_FLAVOUR=fast_math")
endif()

# installed files find urdfdom (cmeel wheel) relative to themselves
if(ROBODYN_BUILD_PYTHON)
  set_target_properties(robodyn PROPERTIES INSTALL_RPATH "$ORIGIN;$ORIGIN/../../cmeel.prefix/lib")
else()
  set_target_properties(robodyn PROPERTIES INSTALL_RPATH "$ORIGIN" INSTALL_RPATH_USE_LINK_PATH TRUE)
endif()

install(TARGETS robodyn EXPORT robodynTargets
  LIBRARY DESTINATION ${ROBODYN_LIB_DIR}
  ARCHIVE DESTINATION ${ROBODYN_LIB_DIR}
  RUNTIME DESTINATION ${ROBODYN_BIN_DIR})
install(DIRECTORY cpp/include/robodyn DESTINATION ${ROBODYN_INCLUDE_DIR})
install(EXPORT robodynTargets NAMESPACE robodyn:: DESTINATION ${ROBODYN_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/robodynConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/robodynConfig.cmake" INSTALL_DESTINATION ${ROBODYN_CMAKE_DIR})
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/robodynConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/robodynConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/robodynConfigVersion.cmake" DESTINATION ${ROBODYN_CMAKE_DIR})

# ---- C++ tests, benchmark, Python module ----
if(ROBODYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
  # no inline code shared by objects of different flags unless identical, in the optimized
  # builds that ship (an unoptimized build emits Eigen's inline functions out of line: see
  # tests/check_odr.py)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND AND CMAKE_GENERATOR MATCHES "Ninja|Makefiles" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang"
     AND CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
    add_test(NAME odr_objects COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/tests/check_odr.py" "${CMAKE_BINARY_DIR}")
  endif()
endif()
if(ROBODYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ROBODYN_BUILD_PYTHON)
  add_subdirectory(python/bindings)
endif()
