# Shared by the ctest driver scripts (cmake -P): include() it, then
#   run_checked("what it is" <command> [args...])
# runs the command and stops the script with a FATAL_ERROR naming `what`, the exit status and
# the command line when it does not exit with 0.
function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}): ${ARGN}")
  endif()
endfunction()
