/* FreeRTOS configuration of the spart images (Cortex-M7 and Cortex-M4F ports, QEMU's mps2
 * boards). docs/embedded.md, "Running under FreeRTOS", says which settings are board-specific
 * and why each of the others is what it is. */
#ifndef SPART_FREERTOS_CONFIG_H
#define SPART_FREERTOS_CONFIG_H

#include <stdint.h>

/* SysTick runs from the processor clock; QEMU's mps2 boards clock it at 25 MHz whatever
 * -icount says about the speed of the instructions. On a real part: its core clock. */
#define configCPU_CLOCK_HZ 25000000UL
#define configTICK_RATE_HZ 1000 /* the plant's 1 kHz: one tick per plant step */
#define configUSE_PREEMPTION 1
#define configUSE_TIME_SLICING 0 /* one task per priority */
#define configUSE_PORT_OPTIMISED_TASK_SELECTION 1
#define configUSE_TICKLESS_IDLE 0
#define configMAX_PRIORITIES 4 /* idle, monitor, controller, plant */
#define configMINIMAL_STACK_SIZE 128
#define configMAX_TASK_NAME_LEN 12
#define configTICK_TYPE_WIDTH_IN_BITS TICK_TYPE_WIDTH_32_BITS
#define configIDLE_SHOULD_YIELD 1
#define configTASK_NOTIFICATION_ARRAY_ENTRIES 1
#define configQUEUE_REGISTRY_SIZE 0
#define configENABLE_BACKWARD_COMPATIBILITY 0
#define configNUM_THREAD_LOCAL_STORAGE_POINTERS 0
#define configUSE_MINI_LIST_ITEM 1
#define configSTACK_DEPTH_TYPE uint32_t
#define configMESSAGE_BUFFER_LENGTH_TYPE size_t
#define configUSE_NEWLIB_REENTRANT 0

/* Static allocation only: no heap in the image (the kernel's CMake links no heap_N.c when
 * FREERTOS_HEAP is unset), the idle task's memory from the kernel. */
#define configSUPPORT_STATIC_ALLOCATION 1
#define configSUPPORT_DYNAMIC_ALLOCATION 0
#define configKERNEL_PROVIDED_STATIC_MEMORY 1
#define configUSE_TIMERS 0
#define configUSE_EVENT_GROUPS 0
#define configUSE_STREAM_BUFFERS 0
#define configUSE_CO_ROUTINES 0
#define configUSE_MUTEXES 0
#define configUSE_RECURSIVE_MUTEXES 0
#define configUSE_COUNTING_SEMAPHORES 0
#define configUSE_QUEUE_SETS 0
#define configUSE_TASK_NOTIFICATIONS 1
#define configUSE_APPLICATION_TASK_TAG 0
#define configUSE_POSIX_ERRNO 0

/* Interrupt priorities (NVIC numbers: larger is lower), written for the part's real priority
 * bits: 3 here, so the values stay right on a part with 3 bits while QEMU's NVIC implements 8.
 * Interrupts numbered 5 << 5 to 7 << 5 may call the FromISR API; the port asserts
 * configMAX_SYSCALL_INTERRUPT_PRIORITY at start-up. The CM7/CM4F ports put SysTick and PendSV
 * at the lowest priority themselves; configKERNEL_INTERRUPT_PRIORITY says the same for ports
 * that read it. */
#define configPRIO_BITS 3
#define configKERNEL_INTERRUPT_PRIORITY (7 << (8 - configPRIO_BITS))
#define configMAX_SYSCALL_INTERRUPT_PRIORITY (5 << (8 - configPRIO_BITS))
#define configMAX_API_CALL_INTERRUPT_PRIORITY configMAX_SYSCALL_INTERRUPT_PRIORITY

/* The vector table names the port's handlers directly (startup.cpp's weak SVC, PendSV and
 * SysTick entries, which these definitions replace); the port checks SVC and PendSV at
 * start-up. */
#define configCHECK_HANDLER_INSTALLATION 1
#define vPortSVCHandler SVC_Handler
#define xPortPendSVHandler PendSV_Handler
#define xPortSysTickHandler SysTick_Handler

/* Hooks (main.cpp): a stack overflow or a failed assertion reports and ends the run with its
 * own exit status. No idle hook: the idle task spins. (A WFI there would save power on a
 * part, but under QEMU 7.2's -icount sleep=off it made the board's timer see 2 ms per 1 ms
 * SysTick tick, so the images leave it out.) */
#define configUSE_IDLE_HOOK 0
#define configUSE_TICK_HOOK 0
#define configUSE_MALLOC_FAILED_HOOK 0
#define configUSE_DAEMON_TASK_STARTUP_HOOK 0
#define configCHECK_FOR_STACK_OVERFLOW 2
#define configGENERATE_RUN_TIME_STATS 0
#define configUSE_TRACE_FACILITY 0
#define configUSE_STATS_FORMATTING_FUNCTIONS 0

#ifdef __cplusplus
extern "C" {
#endif
void spart_rtos_assert_failed(const char* file, int line);
/* CPU time per task (main.cpp): the kernel calls these around every context switch. */
void spart_rtos_switched_in(const void* task);
void spart_rtos_switched_out(const void* task);
#ifdef __cplusplus
}
#endif
#define configASSERT(x)                                  \
  do {                                                   \
    if (!(x)) spart_rtos_assert_failed(__FILE__, __LINE__); \
  } while (0)
#define traceTASK_SWITCHED_IN() spart_rtos_switched_in(pxCurrentTCB)
#define traceTASK_SWITCHED_OUT() spart_rtos_switched_out(pxCurrentTCB)

#define INCLUDE_vTaskDelay 1
#define INCLUDE_xTaskDelayUntil 1
#define INCLUDE_vTaskSuspend 1
#define INCLUDE_uxTaskGetStackHighWaterMark 1
#define INCLUDE_xTaskGetSchedulerState 0
#define INCLUDE_xTaskGetCurrentTaskHandle 1
#define INCLUDE_vTaskPrioritySet 0
#define INCLUDE_uxTaskPriorityGet 0
#define INCLUDE_vTaskDelete 0
#define INCLUDE_xTaskGetIdleTaskHandle 1
#define INCLUDE_eTaskGetState 0
#define INCLUDE_xTaskAbortDelay 0
#define INCLUDE_xTaskGetHandle 0
#define INCLUDE_xTaskResumeFromISR 0

#endif /* SPART_FREERTOS_CONFIG_H */
