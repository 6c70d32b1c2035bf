cmake_minimum_required(VERSION 3.25)
project(saloam VERSION 0.1.0 DESCRIPTION "Semantic LiDAR odometry daemon for the Velodyne HDL-64E" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(SALOAM_CCACHE ccache)
if(SALOAM_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${SALOAM_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SALOAM_CCACHE})
endif()

option(SALOAM_WERROR "Treat compiler warnings as errors" OFF)
set(SALOAM_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party test data (never committed); tests skip when it is absent")
cmake_path(NORMAL_PATH SALOAM_DATA_DIR)

# Build types: Release (default), Debug, RelWithDebInfo, and two sanitizer builds.
# Asan = AddressSanitizer + UndefinedBehaviorSanitizer, Tsan = ThreadSanitizer.
set(_saloam_build_types Release Debug RelWithDebInfo Asan Tsan)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS ${_saloam_build_types})
if(NOT CMAKE_BUILD_TYPE IN_LIST _saloam_build_types)
  message(FATAL_ERROR "CMAKE_BUILD_TYPE '${CMAKE_BUILD_TYPE}' is not one of: ${_saloam_build_types}")
endif()
# -g1: functions and line tables, what the sanitizers' stack traces print; -g's variables and
# types made each of these compiles about 40 % longer (CI builds both trees from scratch).
foreach(lang C CXX)
  set(CMAKE_${lang}_FLAGS_ASAN "-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all")
  set(CMAKE_${lang}_FLAGS_TSAN "-O1 -g1 -fno-omit-frame-pointer -fsanitize=thread")
endforeach()
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined")
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined")
set(CMAKE_EXE_LINKER_FLAGS_TSAN "-fsanitize=thread")
set(CMAKE_SHARED_LINKER_FLAGS_TSAN "-fsanitize=thread")

# Debian packages only; no downloads.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(embree 3.13 REQUIRED)

# The executables allocate with jemalloc (Debian's libjemalloc2): every solve builds a Ceres
# problem of thousands of small blocks and frees it, and glibc's malloc spent about 5 % of a
# run's CPU in that churn (BENCHMARK.md, ## Pipeline). Not in the sanitizer builds, which
# bring their own allocator. OFF links glibc's malloc.
option(SALOAM_JEMALLOC "Link the executables with jemalloc" ON)
if(CMAKE_BUILD_TYPE MATCHES "^(Asan|Tsan)$")
  set(SALOAM_JEMALLOC OFF)
endif()
if(SALOAM_JEMALLOC)
  find_library(SALOAM_JEMALLOC_LIBRARY jemalloc REQUIRED)
endif()

# The one place compiler options are set: every target of the project calls this.
function(saloam_target_options target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
    -Wimplicit-fallthrough -Wformat=2 -Wmissing-declarations)
  if(SALOAM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A library target for one folder; sources default to every .cpp in that folder.
# Usage: saloam_add_library(saloam_name [SOURCES ...] [DEPS ...])
function(saloam_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT L_SOURCES)
    file(GLOB L_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  endif()
  if(L_SOURCES)
    add_library(${name} STATIC ${L_SOURCES})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${L_DEPS})
    saloam_target_options(${name})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${L_DEPS})
  endif()
endfunction()

# The allocator of an executable that runs the pipeline (SALOAM_JEMALLOC above);
# SALOAM_JEMALLOC=1 in its sources when it is jemalloc.
function(saloam_link_allocator target)
  if(SALOAM_JEMALLOC)
    target_link_libraries(${target} PRIVATE ${SALOAM_JEMALLOC_LIBRARY})
    target_compile_definitions(${target} PRIVATE SALOAM_JEMALLOC=1)
  endif()
endfunction()

# A `saloam-*` tool (or the daemon) in build/bin/.
function(saloam_add_executable name)
  cmake_parse_arguments(E "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${E_SOURCES})
  target_link_libraries(${name} PRIVATE ${E_DEPS})
  saloam_target_options(${name})
  saloam_link_allocator(${name})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

# Adds every child folder that has a CMakeLists.txt, in name order, so that a new stage is
# a new folder and nothing else.
macro(saloam_add_subdirectories)
  file(GLOB _children CONFIGURE_DEPENDS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _children)
  foreach(_child IN LISTS _children)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_child} AND
       EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_child}/CMakeLists.txt)
      add_subdirectory(${_child})
    endif()
  endforeach()
endmacro()

# Installs like a Debian package unless told otherwise: /usr/bin, /usr/lib/systemd/system,
# /etc/saloam (fixed at configure time: the unit names the binary and the config).
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()

enable_testing()
add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(systemd)    # the unit
add_subdirectory(packaging)  # config, DBC, calibrations, docs; CPack (.deb)
add_subdirectory(tests)
