# ctest driver: install this build into a fresh prefix, then configure, build and run the
# downstream project tests/downstream against it with find_package(cagecast CONFIG REQUIRED).
#   cmake -DBUILD_DIR=... -DSOURCE=<tests/downstream> -DWORK=<dir> -DGENERATOR=... -DC_COMPILER=...
#         -DCXX_COMPILER=... -P downstream.cmake
file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")
set(build "${WORK}/build")

include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")

run_checked("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
run_checked("configure downstream" "${CMAKE_COMMAND}" -S "${SOURCE}" -B "${build}" -G "${GENERATOR}"
            -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
            "-DCMAKE_C_COMPILER=${C_COMPILER}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
run_checked("build downstream" "${CMAKE_COMMAND}" --build "${build}")
run_checked("run downstream" "${build}/downstream_c")
