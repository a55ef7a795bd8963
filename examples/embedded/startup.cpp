// Startup of the bare-metal image (Cortex-M, the mps2 boards' memory map in link.ld): the
// vector table, then Reset_Handler enables the FPU, copies .data, zeroes .bss, runs the static
// constructors, calls the application (controller_main) and exits with its status through
// semihosting. A fault exits with status 3, naming the exception, so a crash ends the run
// instead of hanging it. SVCall, PendSV and SysTick are weak entries: an RTOS port that defines
// SVC_Handler, PendSV_Handler and SysTick_Handler (examples/freertos) takes them over.
#include "semihosting.hpp"

#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int controller_main();  // the application (main.cpp); C++ does not let code call main()
void Reset_Handler();
void spart_start();
void Fault_Handler();
void SVC_Handler() __attribute__((weak, alias("Fault_Handler")));
void PendSV_Handler() __attribute__((weak, alias("Fault_Handler")));
void SysTick_Handler() __attribute__((weak, alias("Fault_Handler")));
}

void Fault_Handler() {
  std::uint32_t exception;
  __asm__ volatile("mrs %0, ipsr" : "=r"(exception));
  spart::embedded::Text t;
  (t << "spart-embedded: fault (exception " << static_cast<unsigned>(exception & 0x1FFu)
     << ": 2 NMI, 3 HardFault, 4 MemManage, 5 BusFault, 6 UsageFault, 11 SVCall, 12 DebugMonitor, 14 PendSV, "
        "15 SysTick)").print();
  spart::embedded::exit(3);
}

// CPACR: full access to coprocessors 10 and 11 (the FPU), in assembly so that no compiled
// floating-point instruction can be scheduled before it; then the C++ part.
__attribute__((naked, noreturn)) void Reset_Handler() {
  __asm__ volatile(
      "ldr r0, =0xE000ED88\n\t"
      "ldr r1, [r0]\n\t"
      "orr r1, r1, #0xF00000\n\t"
      "str r1, [r0]\n\t"
      "dsb\n\t"
      "isb\n\t"
      "b spart_start\n\t");
}

void spart_start() {
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (void (**f)() = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  spart::embedded::exit(controller_main());
}

// The 16 system entries of the ARMv7-M vector table: initial stack pointer, reset, then NMI,
// HardFault, MemManage, BusFault, UsageFault, 4 reserved, SVCall, DebugMonitor, reserved,
// PendSV, SysTick. Every exception not taken over ends the run with status 3 (the images enable
// no interrupt and need no IRQ entries).
__attribute__((section(".isr_vector"), used)) void* const vector_table[16] = {
    &_estack,
    reinterpret_cast<void*>(&Reset_Handler),
    reinterpret_cast<void*>(&Fault_Handler),  // NMI
    reinterpret_cast<void*>(&Fault_Handler),  // HardFault
    reinterpret_cast<void*>(&Fault_Handler),  // MemManage
    reinterpret_cast<void*>(&Fault_Handler),  // BusFault
    reinterpret_cast<void*>(&Fault_Handler),  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    reinterpret_cast<void*>(&SVC_Handler),
    reinterpret_cast<void*>(&Fault_Handler),  // DebugMonitor
    nullptr,
    reinterpret_cast<void*>(&PendSV_Handler),
    reinterpret_cast<void*>(&SysTick_Handler),
};
