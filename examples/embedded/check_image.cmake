# Fails when the image links anything of the heap, of exceptions, of RTTI or of newlib's stdio;
# prints its section sizes. The image must have its symbols (ENTRY names one that must be there):
# a stripped ELF would pass every check.
#   cmake -DELF=image.elf [-DENTRY=controller_main] -P check_image.cmake
execute_process(COMMAND arm-none-eabi-nm -C ${ELF} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "arm-none-eabi-nm ${ELF} failed")
endif()
if(NOT DEFINED ENTRY)
  set(ENTRY controller_main)
endif()
if(NOT symbols MATCHES "[ \n][Tt] ${ENTRY}\n")
  message(FATAL_ERROR "${ELF} has no symbol ${ENTRY}: stripped? (the checks below need the symbols)")
endif()
set(found)
foreach(name malloc free calloc realloc _sbrk _malloc_r _free_r _realloc_r _calloc_r  # heap
             pvPortMalloc vPortFree                                                     # FreeRTOS heap
             __cxa_throw __cxa_allocate_exception __cxa_begin_catch                    # exceptions
             printf _vfprintf_r puts fwrite fputs _write_r __sinit)                    # newlib stdio
  if(symbols MATCHES "[ \n][TtWwDdBbRr] ${name}\n")
    list(APPEND found ${name})
  endif()
endforeach()
if(symbols MATCHES "[ \n][TtWw] operator (new|delete)")
  list(APPEND found "operator new/delete")
endif()
if(symbols MATCHES "typeinfo for|__cxxabiv1")
  list(APPEND found "RTTI (typeinfo)")
endif()
execute_process(COMMAND arm-none-eabi-size -A ${ELF} OUTPUT_VARIABLE sizes)
string(REGEX MATCH "\n\\.text +([0-9]+)" _ "${sizes}")
set(text ${CMAKE_MATCH_1})
string(REGEX MATCH "\n\\.data +([0-9]+)" _ "${sizes}")
set(data ${CMAKE_MATCH_1})
string(REGEX MATCH "\n\\.bss +([0-9]+)" _ "${sizes}")
set(bss ${CMAKE_MATCH_1})
message(STATUS "sizes: .text ${text} .data ${data} .bss ${bss} bytes")
if(found)
  message(FATAL_ERROR "the image links ${found}")
endif()
message(STATUS "no heap, exception, RTTI or stdio symbols in ${ELF}")
