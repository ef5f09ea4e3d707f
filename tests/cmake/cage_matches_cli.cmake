# ctest driver: the C program's cage equals the CLI's.
#   cmake -DCLI=... -DPROGRAM=... -DCOMPARE=... -DDATA=<data/makehuman> -DWORK=<dir> -P cage_matches_cli.cmake
foreach(variable CLI PROGRAM COMPARE DATA WORK)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "${variable} is not set")
  endif()
endforeach()
file(MAKE_DIRECTORY "${WORK}")
set(skin "${DATA}/template.obj")
set(skeleton "${DATA}/template.skeleton.json")

include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")

run_checked("the C program" "${PROGRAM}" "${skin}" "${skeleton}" "${WORK}/cage_from_c.obj")
run_checked("cagecast cage" "${CLI}" cage --skin "${skin}" --skeleton "${skeleton}"
            --end-joints hand_l,hand_r,foot_l,foot_r,head --density 8,4,2 -o "${WORK}/cage_from_cli.obj")
run_checked("the comparison" "${COMPARE}" "${WORK}/cage_from_c.obj" "${WORK}/cage_from_cli.obj" 1e-15)
