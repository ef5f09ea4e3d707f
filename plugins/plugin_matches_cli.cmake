# ctest driver: the plug-in's deformed muscle pack equals `cagecast retarget --embed` (1e-12),
# skin fit included.
#   cmake -DCLI=... -DHOST=... -DMODULE=... -DCOMPARE=... -DDATA=... -DWORK=... -DTARGET=muscular
#         [-DDENSITY=8,4,2] [-DREPAIR=ON] -P plugin_matches_cli.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/cli")

include("${CMAKE_CURRENT_LIST_DIR}/../tests/cmake/run_checked.cmake")

if(NOT DEFINED DENSITY)
  set(DENSITY 8,8,4)
endif()
set(cli_repair --no-repair)
set(host_repair "")
if(REPAIR)
  set(cli_repair "")
  set(host_repair repair)
endif()

run_checked("cagecast retarget" "${CLI}" retarget --density ${DENSITY} ${cli_repair}
  --template-skin "${DATA}/template.obj" --template-skeleton "${DATA}/template.skeleton.json"
  --target-skin "${DATA}/${TARGET}.obj" --target-skeleton "${DATA}/${TARGET}.skeleton.json"
  --end-joints hand_l,hand_r,foot_l,foot_r,head --embed "${DATA}/template_muscles.obj" -o "${WORK}/cli")
run_checked("the plug-in" "${HOST}" "${MODULE}" retarget "${DATA}" "${TARGET}" "${WORK}/plugin_muscles.obj" ${DENSITY} ${host_repair})
run_checked("the comparison" "${COMPARE}" "${WORK}/plugin_muscles.obj" "${WORK}/cli/template_muscles.obj" 1e-12)
