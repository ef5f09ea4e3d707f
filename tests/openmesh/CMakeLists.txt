# The OpenMesh harness (Debian: libopenmesh-dev). OpenMesh's package defines the targets
# OpenMeshCore and OpenMeshTools, without a namespace or a version file.
add_executable(openmesh_harness openmesh_harness.cpp)
target_link_libraries(openmesh_harness PRIVATE cagecast::cagecast cagecast_sample_io cagecast_test_checks cagecast_strict OpenMeshCore)
set_target_properties(openmesh_harness PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's PropertyT<Vec3d>::push_back
# (a std::vector of default-constructed points, inlined from the system headers).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(openmesh_harness PRIVATE -Wno-maybe-uninitialized)
endif()

file(MAKE_DIRECTORY "${cagecast_test_work}/openmesh")
add_test(NAME openmesh_characters COMMAND openmesh_harness characters "${cagecast_data_dir}")
add_test(NAME openmesh_muscle_pack COMMAND openmesh_harness muscles "${cagecast_data_dir}")
add_test(NAME openmesh_retarget_distances COMMAND openmesh_harness distances "${cagecast_data_dir}")
add_test(NAME openmesh_broken_meshes COMMAND openmesh_harness broken "${cagecast_test_work}/openmesh")
set_tests_properties(openmesh_characters openmesh_muscle_pack openmesh_retarget_distances openmesh_broken_meshes PROPERTIES TIMEOUT 300)
