# ctest driver: the installed plug-in loads from <prefix>/lib/cagecast/plug-ins and finds the
# installed libcagecast.so through its rpath ($ORIGIN/../..), with no copy beside it.
#   cmake -DBUILD_DIR=... -DWORK=... -DLIBDIR=lib -DHOST=... -DDATA=... -P plugin_installed.cmake
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${WORK}/prefix" OUTPUT_QUIET RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "install failed (${result})")
endif()
set(module "${WORK}/prefix/${LIBDIR}/cagecast/plug-ins/sample_deformer.so")
file(GLOB beside "${WORK}/prefix/${LIBDIR}/cagecast/plug-ins/libcagecast.so*")
if(beside)
  message(FATAL_ERROR "the install has a copy of libcagecast.so beside the plug-in; the test needs the rpath to ../..")
endif()
execute_process(COMMAND "${HOST}" "${module}" statuses "${DATA}" RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "the installed plug-in failed (${result})")
endif()
