# Runs two programs and fails unless their outputs are identical. Arguments: A, B, WORK_DIR.
execute_process(COMMAND ${A} OUTPUT_FILE ${WORK_DIR}/a.txt RESULT_VARIABLE ra)
execute_process(COMMAND ${B} OUTPUT_FILE ${WORK_DIR}/b.txt RESULT_VARIABLE rb)
if(NOT ra EQUAL 0 OR NOT rb EQUAL 0)
  message(FATAL_ERROR "a program failed (${ra}, ${rb})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK_DIR}/a.txt ${WORK_DIR}/b.txt
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "outputs differ: ${WORK_DIR}/a.txt ${WORK_DIR}/b.txt")
endif()
file(STRINGS ${WORK_DIR}/a.txt lines)
list(LENGTH lines count)
message(STATUS "identical outputs (${count} lines)")
