# C and C++ tests of the C API, the header checks, the export check and the downstream
# package test. Test names: c_*, cpp_*, header_*, exports_*, downstream_*, openmesh_* (openmesh/).

# Shared OBJ / skeleton JSON readers of the test programs and the plugin host.
add_library(cagecast_sample_io STATIC c/sample_io.c)
target_include_directories(cagecast_sample_io PUBLIC c)
target_link_libraries(cagecast_sample_io PRIVATE cagecast_strict)
set_target_properties(cagecast_sample_io PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                    POSITION_INDEPENDENT_CODE ON)

# The check counter and report lines of the C++ test programs (cpp/checks.hpp, header only).
add_library(cagecast_test_checks INTERFACE)
target_include_directories(cagecast_test_checks INTERFACE cpp)

function(cagecast_c_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cagecast::cagecast cagecast_sample_io cagecast_strict m)
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
endfunction()

function(cagecast_cxx_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cagecast::cagecast cagecast_sample_io cagecast_strict)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
endfunction()

cagecast_c_program(cage_build c/cage_build.c)
cagecast_c_program(obj_compare c/obj_compare.c)
cagecast_c_program(prepare_envelope c/prepare_envelope.c)
cagecast_c_program(header_c99 c/header_c99.c)
cagecast_cxx_program(header_cpp17 cpp/header_cpp17.cpp)
cagecast_cxx_program(raii_test cpp/raii_test.cpp)
target_link_libraries(raii_test PRIVATE cagecast_test_checks)

add_test(NAME header_c99 COMMAND header_c99)
add_test(NAME header_cpp17 COMMAND header_cpp17)
add_test(NAME c_prepare_envelope COMMAND prepare_envelope)
add_test(NAME cpp_raii_wrapper COMMAND raii_test "${cagecast_data_dir}/template.obj" "${cagecast_data_dir}/template.skeleton.json")
add_test(NAME c_cage_build_matches_cli
  COMMAND "${CMAKE_COMMAND}" "-DCLI=${CAGECAST_CLI}" "-DPROGRAM=$<TARGET_FILE:cage_build>"
          "-DCOMPARE=$<TARGET_FILE:obj_compare>" "-DDATA=${cagecast_data_dir}" "-DWORK=${cagecast_test_work}/cage_build"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/cage_matches_cli.cmake")
add_test(NAME exports_only_cagecast_symbols
  COMMAND "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DLIBRARY=${CAGECAST_LIBRARY_FILE}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/exports_only_cagecast.cmake")
add_test(NAME downstream_find_package
  COMMAND "${CMAKE_COMMAND}" "-DBUILD_DIR=${PROJECT_BINARY_DIR}" "-DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/downstream"
          "-DWORK=${cagecast_test_work}/downstream" "-DGENERATOR=${CMAKE_GENERATOR}"
          "-DC_COMPILER=${CMAKE_C_COMPILER}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/downstream.cmake")

if(CAGECAST_OPENMESH_TESTS)
  find_package(OpenMesh CONFIG QUIET)
  if(OpenMesh_FOUND)
    add_subdirectory(openmesh)
  else()
    message(WARNING "OpenMesh not found (Debian: apt-get install libopenmesh-dev): the openmesh_* tests are not built")
  endif()
endif()

# No test may hang the suite.
get_property(cagecast_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cagecast_tests} PROPERTIES TIMEOUT 300)
