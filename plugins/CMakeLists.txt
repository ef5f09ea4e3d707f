# The sample deformer module (a Maya-style plug-in using cagecast.hpp) and the host that loads
# it. Test names: plugin_*.
#
# The module finds libcagecast.so.<major> (its SONAME) through its rpath: $ORIGIN (a copy beside it, as a Maya
# plug-in folder ships its libraries) and $ORIGIN/../.. (the library directory of an install,
# where the module sits in <libdir>/cagecast/plug-ins). The host links neither.
add_library(sample_deformer MODULE
  sample_deformer/plugin.cpp
  sample_deformer/cage_retarget_node.cpp)
target_include_directories(sample_deformer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sample_deformer PRIVATE cagecast::cagecast cagecast_strict)
target_link_options(sample_deformer PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/sample_deformer/exports.map")
set_property(TARGET sample_deformer APPEND PROPERTY LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sample_deformer/exports.map")
set_target_properties(sample_deformer PROPERTIES
  PREFIX ""
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/plug-ins"
  BUILD_WITH_INSTALL_RPATH ON
  INSTALL_RPATH "$ORIGIN:$ORIGIN/../..")
add_custom_command(TARGET sample_deformer POST_BUILD
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${CAGECAST_LIBRARY_FILE}" "$<TARGET_FILE_DIR:sample_deformer>/${CAGECAST_SONAME}"
  COMMENT "${CAGECAST_SONAME} beside the plug-in")
install(TARGETS sample_deformer LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/cagecast/plug-ins")

add_executable(plugin_host host/host_main.cpp host/plugin_host.cpp)
target_include_directories(plugin_host PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(plugin_host PRIVATE cagecast_sample_io cagecast_strict ${CMAKE_DL_LIBS} Threads::Threads)
set_target_properties(plugin_host PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)

set(plugin_module "$<TARGET_FILE:sample_deformer>")
set(plugin_work "${cagecast_test_work}/plugin")
file(MAKE_DIRECTORY "${plugin_work}")
add_test(NAME plugin_matches_cli_retarget
  COMMAND "${CMAKE_COMMAND}" "-DCLI=${CAGECAST_CLI}" "-DHOST=$<TARGET_FILE:plugin_host>" "-DMODULE=${plugin_module}"
          "-DCOMPARE=$<TARGET_FILE:obj_compare>" "-DDATA=${cagecast_data_dir}" "-DWORK=${plugin_work}/retarget" -DTARGET=muscular
          -P "${CMAKE_CURRENT_SOURCE_DIR}/plugin_matches_cli.cmake")
add_test(NAME plugin_matches_cli_retarget_repaired
  COMMAND "${CMAKE_COMMAND}" "-DCLI=${CAGECAST_CLI}" "-DHOST=$<TARGET_FILE:plugin_host>" "-DMODULE=${plugin_module}"
          "-DCOMPARE=$<TARGET_FILE:obj_compare>" "-DDATA=${cagecast_data_dir}" "-DWORK=${plugin_work}/retarget_repaired" -DTARGET=fat
          -DDENSITY=8,4,2 -DREPAIR=ON -P "${CMAKE_CURRENT_SOURCE_DIR}/plugin_matches_cli.cmake")
add_test(NAME plugin_concurrent_nodes COMMAND plugin_host "${plugin_module}" concurrent "${cagecast_data_dir}")
add_test(NAME plugin_dirty_tracking COMMAND plugin_host "${plugin_module}" dirty "${cagecast_data_dir}")
add_test(NAME plugin_cancel_during_bind COMMAND plugin_host "${plugin_module}" cancel "${cagecast_data_dir}")
add_test(NAME plugin_status_mapping COMMAND plugin_host "${plugin_module}" statuses "${cagecast_data_dir}")
# Leaks, 50 rounds of load / use / unload: LeakSanitizer (part of ASan in the sanitizer build;
# otherwise a host linked with -fsanitize=leak, which tracks every allocation in the process,
# the module's and cagecast's included). Valgrind, when installed, also runs a few rounds
# checking memory accesses and definite leaks.
if(CAGECAST_SANITIZE)
  add_test(NAME plugin_reload_no_leaks COMMAND plugin_host "${plugin_module}" reload "${cagecast_data_dir}" 50)
else()
  add_executable(plugin_host_lsan host/host_main.cpp host/plugin_host.cpp)
  target_include_directories(plugin_host_lsan PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(plugin_host_lsan PRIVATE cagecast_sample_io cagecast_strict ${CMAKE_DL_LIBS} Threads::Threads)
  target_compile_options(plugin_host_lsan PRIVATE -fsanitize=leak -fno-omit-frame-pointer)
  target_link_options(plugin_host_lsan PRIVATE -fsanitize=leak)
  set_target_properties(plugin_host_lsan PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  add_test(NAME plugin_reload_no_leaks COMMAND plugin_host_lsan "${plugin_module}" reload "${cagecast_data_dir}" 50)
  find_program(VALGRIND_EXECUTABLE valgrind)
  if(VALGRIND_EXECUTABLE)
    add_test(NAME plugin_reload_valgrind
      COMMAND "${VALGRIND_EXECUTABLE}" --quiet --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=1
              "--suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp"
              "$<TARGET_FILE:plugin_host>" "${plugin_module}" reload "${cagecast_data_dir}" 3)
    set_tests_properties(plugin_reload_valgrind PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "valgrind not found: plugin_reload_valgrind is not registered")
  endif()
endif()
add_test(NAME plugin_exports_entry_points_only
  COMMAND "${CMAKE_COMMAND}" "-DNM=${CMAKE_NM}" "-DLIBRARY=${plugin_module}" "-DPATTERN=^(initializePlugin|uninitializePlugin)$"
          -P "${PROJECT_SOURCE_DIR}/tests/cmake/exports_only_cagecast.cmake")
set_tests_properties(plugin_matches_cli_retarget plugin_matches_cli_retarget_repaired plugin_concurrent_nodes plugin_dirty_tracking plugin_cancel_during_bind
                     plugin_status_mapping plugin_reload_no_leaks plugin_exports_entry_points_only PROPERTIES TIMEOUT 300)
add_test(NAME plugin_loads_from_install_tree
  COMMAND "${CMAKE_COMMAND}" "-DBUILD_DIR=${PROJECT_BINARY_DIR}" "-DWORK=${plugin_work}/install" "-DLIBDIR=${CMAKE_INSTALL_LIBDIR}"
          "-DHOST=$<TARGET_FILE:plugin_host>" "-DDATA=${cagecast_data_dir}" -P "${CMAKE_CURRENT_SOURCE_DIR}/plugin_installed.cmake")
set_tests_properties(plugin_loads_from_install_tree PROPERTIES TIMEOUT 300)
