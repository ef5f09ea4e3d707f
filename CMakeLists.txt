# cagecast for C and C++ users: builds the Rust library with cargo, exposes it as the
# imported target cagecast::cagecast, builds and registers the C/C++ tests, and installs the
# shared library (stripped, SONAME libcagecast.so.<major>, debug info split off), the static
# library, the CLI, the headers, a pkg-config file and a CMake package
# (find_package(cagecast CONFIG)).
#
#   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build && ctest --test-dir build
#
# Options:
#   CAGECAST_CARGO_TARGET_DIR  cargo's target directory (default: $ENV{CARGO_TARGET_DIR}, else
#                              <build>/cargo); several build trees may share one.
#   CAGECAST_SANITIZE          build the C/C++ tests and plugins with -fsanitize=address,undefined
#   CAGECAST_BUILD_TESTS       build tests/ and register them with ctest (default ON)
#   CAGECAST_BUILD_PLUGINS     build plugins/ (the sample deformer and its host; default ON)
#   CAGECAST_OPENMESH_TESTS    build tests/openmesh when OpenMesh is found (default ON)
cmake_minimum_required(VERSION 3.20)

# The version comes from Cargo.toml, the one place it is written.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" cagecast_version_line REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"" LIMIT_COUNT 1)
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" cagecast_version "${cagecast_version_line}")
project(cagecast VERSION ${cagecast_version} LANGUAGES C CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(cagecast_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(cagecast_multi_config)
  message(FATAL_ERROR "cagecast's CMake build supports single-configuration generators (Unix Makefiles, Ninja); pass -DCMAKE_BUILD_TYPE")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug, Release, RelWithDebInfo or MinSizeRel" FORCE)
endif()

option(CAGECAST_SANITIZE "Build the C/C++ tests and plugins with AddressSanitizer and UBSan" OFF)
option(CAGECAST_BUILD_TESTS "Build the C/C++ tests and register them with ctest" ON)
option(CAGECAST_BUILD_PLUGINS "Build the sample deformer plugin and its host" ON)
option(CAGECAST_OPENMESH_TESTS "Build the OpenMesh harness when OpenMesh is installed" ON)
if(DEFINED ENV{CARGO_TARGET_DIR} AND NOT "$ENV{CARGO_TARGET_DIR}" STREQUAL "")
  set(cagecast_default_target_dir "$ENV{CARGO_TARGET_DIR}")
else()
  set(cagecast_default_target_dir "${CMAKE_BINARY_DIR}/cargo")
endif()
set(CAGECAST_CARGO_TARGET_DIR "${cagecast_default_target_dir}" CACHE PATH "cargo's target directory")

# ---------------------------------------------------------------- the Rust library, via cargo
find_program(CARGO_EXECUTABLE cargo HINTS "$ENV{CARGO_HOME}/bin" "$ENV{HOME}/.cargo/bin" REQUIRED)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(cagecast_cargo_profile_flag "")
  set(cagecast_cargo_profile_dir debug)
else()
  set(cagecast_cargo_profile_flag "--release")
  set(cagecast_cargo_profile_dir release)
endif()
set(cagecast_cargo_out "${CAGECAST_CARGO_TARGET_DIR}/${cagecast_cargo_profile_dir}")
set(cagecast_cargo_library "${cagecast_cargo_out}/libcagecast.so")
set(CAGECAST_CLI "${cagecast_cargo_out}/cagecast${CMAKE_EXECUTABLE_SUFFIX}")
# The ABI policy (README "C API", build.rs): SONAME libcagecast.so.<major>, per minor while 0.x.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(CAGECAST_SONAME "libcagecast.so.0.${PROJECT_VERSION_MINOR}")
else()
  set(CAGECAST_SONAME "libcagecast.so.${PROJECT_VERSION_MAJOR}")
endif()
# The staged library: what the tests link and run against and what is installed.
set(cagecast_stage "${PROJECT_BINARY_DIR}/lib")
set(CAGECAST_LIBRARY_FILE "${cagecast_stage}/libcagecast.so.${PROJECT_VERSION}")
set(CAGECAST_STATIC_LIBRARY_FILE "${cagecast_stage}/libcagecast.a")

# cargo tracks its own dependencies, so it runs on every build (a no-op when nothing changed;
# the library's time stamp then stays, and nothing downstream relinks). --locked: use the
# checked-in Cargo.lock as it is.
add_custom_target(cagecast_cargo ALL
  COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${CAGECAST_CARGO_TARGET_DIR}"
          "${CARGO_EXECUTABLE}" build ${cagecast_cargo_profile_flag} --locked
          --manifest-path "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" --lib --bin cagecast
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE=${cagecast_cargo_library}" "-DSTATIC=${cagecast_cargo_out}/libcagecast.a"
          "-DSTAGE=${cagecast_stage}" "-DVERSION=${PROJECT_VERSION}" "-DSONAME=${CAGECAST_SONAME}"
          "-DOBJCOPY=${CMAKE_OBJCOPY}" "-DSTRIP=${CMAKE_STRIP}" -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/stage_library.cmake"
  BYPRODUCTS "${CAGECAST_LIBRARY_FILE}" "${CAGECAST_STATIC_LIBRARY_FILE}" "${CAGECAST_CLI}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  USES_TERMINAL
  COMMENT "cargo build ${cagecast_cargo_profile_flag} (cagecast library and CLI)")

add_library(cagecast::cagecast SHARED IMPORTED GLOBAL)
set_target_properties(cagecast::cagecast PROPERTIES
  IMPORTED_LOCATION "${CAGECAST_LIBRARY_FILE}"
  IMPORTED_SONAME "${CAGECAST_SONAME}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_dependencies(cagecast::cagecast cagecast_cargo)
# The Rust runtime of a static libcagecast.a needs these system libraries.
set(cagecast_static_system_libs pthread dl m)
add_library(cagecast::cagecast_static STATIC IMPORTED GLOBAL)
set_target_properties(cagecast::cagecast_static PROPERTIES
  IMPORTED_LOCATION "${CAGECAST_STATIC_LIBRARY_FILE}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include"
  INTERFACE_LINK_LIBRARIES "${cagecast_static_system_libs}")
add_dependencies(cagecast::cagecast_static cagecast_cargo)

# ---------------------------------------------------------------- flags of our own C/C++ code
add_library(cagecast_strict INTERFACE)
target_compile_options(cagecast_strict INTERFACE -Wall -Wextra -Werror -pedantic)
if(CAGECAST_SANITIZE)
  set(cagecast_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(cagecast_strict INTERFACE ${cagecast_sanitize_flags})
  target_link_options(cagecast_strict INTERFACE ${cagecast_sanitize_flags})
endif()

# ---------------------------------------------------------------- tests and plugins
set(cagecast_data_dir "${PROJECT_SOURCE_DIR}/data/makehuman")
set(cagecast_test_work "${PROJECT_BINARY_DIR}/test-work")
if(CAGECAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAGECAST_BUILD_PLUGINS)
  if(NOT CAGECAST_BUILD_TESTS)
    message(FATAL_ERROR "CAGECAST_BUILD_PLUGINS needs CAGECAST_BUILD_TESTS (the host shares the test readers)")
  endif()
  find_package(Threads REQUIRED)
  add_subdirectory(plugins)
endif()

# ---------------------------------------------------------------- install and package
install(PROGRAMS "${CAGECAST_LIBRARY_FILE}" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${CAGECAST_LIBRARY_FILE}.debug" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${cagecast_stage}/${CAGECAST_SONAME}" "${cagecast_stage}/libcagecast.so" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${CAGECAST_STATIC_LIBRARY_FILE}" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(PROGRAMS "${CAGECAST_CLI}" DESTINATION "${CMAKE_INSTALL_BINDIR}")
configure_file(cmake/cagecast.pc.in "${CMAKE_CURRENT_BINARY_DIR}/cagecast.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/cagecast.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
install(FILES include/cagecast.h include/cagecast.hpp DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
set(cagecast_package_dir "${CMAKE_INSTALL_LIBDIR}/cmake/cagecast")
configure_package_config_file(cmake/cagecastConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/cagecastConfig.cmake"
  INSTALL_DESTINATION "${cagecast_package_dir}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
# The ABI policy: within a major version a newer minor only adds, so any 1.y >= the requested
# version is compatible (SameMinorVersion would be the rule of 0.x versions).
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/cagecastConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/cagecastConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/cagecastConfigVersion.cmake"
  DESTINATION "${cagecast_package_dir}")
