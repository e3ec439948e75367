# cmake -DEEH=path/to/eeh -DWHAT=--man|--bash-completion -DOUT=file -P eeh_gendoc.cmake
# Runs `eeh help WHAT` (src/cli/gendoc.c) and writes its output to OUT, via
# a temporary file, so a failed run leaves no half-written OUT.
execute_process(COMMAND ${EEH} help ${WHAT} OUTPUT_FILE ${OUT}.tmp RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUT}.tmp)
  message(FATAL_ERROR "`${EEH} help ${WHAT}` failed (${rc})")
endif()
file(RENAME ${OUT}.tmp ${OUT})
