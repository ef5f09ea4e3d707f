# Build step after cargo: stages the shared library as an installed system would hold it,
#   <STAGE>/libcagecast.so.<version>        stripped (the exported symbols stay)
#   <STAGE>/libcagecast.so.<version>.debug  its debug info, found by gdb, valgrind and the
#                                           sanitizers' symbolizer through .gnu_debuglink
#   <STAGE>/libcagecast.so.<major>          -> libcagecast.so.<version> (the SONAME)
#   <STAGE>/libcagecast.so                  -> libcagecast.so.<major> (for the linker)
# and copies the static library beside them. Runs only when cargo's library is newer.
#   cmake -DSOURCE=<cargo's libcagecast.so> -DSTATIC=<cargo's libcagecast.a> -DSTAGE=<dir>
#         -DVERSION=1.0.0 -DSONAME=libcagecast.so.1 -DOBJCOPY=... -DSTRIP=... -P stage_library.cmake
set(real "${STAGE}/libcagecast.so.${VERSION}")
file(MAKE_DIRECTORY "${STAGE}")
if(NOT EXISTS "${real}" OR "${SOURCE}" IS_NEWER_THAN "${real}")
  set(scratch "${STAGE}/.libcagecast.so.${VERSION}.tmp")
  file(COPY_FILE "${SOURCE}" "${scratch}")
  execute_process(COMMAND "${OBJCOPY}" --only-keep-debug "${scratch}" "${real}.debug" RESULT_VARIABLE r1)
  execute_process(COMMAND "${STRIP}" --strip-debug --strip-unneeded "${scratch}" RESULT_VARIABLE r2)
  execute_process(COMMAND "${OBJCOPY}" "--add-gnu-debuglink=${real}.debug" "${scratch}" WORKING_DIRECTORY "${STAGE}" RESULT_VARIABLE r3)
  if(NOT (r1 EQUAL 0 AND r2 EQUAL 0 AND r3 EQUAL 0))
    file(REMOVE "${scratch}")
    message(FATAL_ERROR "splitting the debug info off ${SOURCE} failed (${r1}, ${r2}, ${r3})")
  endif()
  file(RENAME "${scratch}" "${real}")
endif()
file(CREATE_LINK "libcagecast.so.${VERSION}" "${STAGE}/${SONAME}" SYMBOLIC)
file(CREATE_LINK "${SONAME}" "${STAGE}/libcagecast.so" SYMBOLIC)
if(NOT EXISTS "${STAGE}/libcagecast.a" OR "${STATIC}" IS_NEWER_THAN "${STAGE}/libcagecast.a")
  file(COPY_FILE "${STATIC}" "${STAGE}/libcagecast.a")
endif()
