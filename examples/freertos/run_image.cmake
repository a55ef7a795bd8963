# Runs a FreeRTOS image on QEMU's board with -icount shift=SHIFT,sleep=off (deterministic: the
# emulated clock advances 2^SHIFT ns per instruction, repeatably) and fails unless it exits
# with STATUS, its last line is the image's result line and (if given) its output matches EXPECT.
# ARGUMENT is passed to the image as its command line (semihosting), e.g. overload=100000/100.
#   cmake -DELF=image.elf -DMACHINE=mps2-an500 -DSHIFT=3 -DSTATUS=0 [-DEXPECT=regex] [-DARGUMENT=...]
#         -P run_image.cmake
set(semihosting enable=on,target=native,chardev=semihost)
if(DEFINED ARGUMENT)
  string(APPEND semihosting ",arg=spart_freertos,arg=${ARGUMENT}")
endif()
execute_process(
  COMMAND timeout 120 qemu-system-arm -M ${MACHINE} -display none -monitor none -serial null
          -chardev stdio,id=semihost -semihosting-config ${semihosting}
          -icount shift=${SHIFT},sleep=off -kernel ${ELF}
  OUTPUT_VARIABLE output ERROR_VARIABLE errors RESULT_VARIABLE status)
message("${output}${errors}")
if(NOT status STREQUAL "${STATUS}")
  message(FATAL_ERROR "exit status ${status}, expected ${STATUS} (-icount shift=${SHIFT})")
endif()
if(NOT output MATCHES "spart-freertos: result [A-Z-]+ \\(status ${STATUS}\\)\n$")
  message(FATAL_ERROR "the output does not end in the image's result line")
endif()
if(DEFINED EXPECT AND NOT output MATCHES "${EXPECT}")
  message(FATAL_ERROR "the output does not match: ${EXPECT}")
endif()
