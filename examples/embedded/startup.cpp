// Startup of the bare-metal image (Cortex-M, the mps2 boards' memory map in link.ld): the
// vector table, then Reset_Handler enables the FPU, copies .data, zeroes .bss, runs the static
// constructors, calls the application (controller_main) and exits with its status through semihosting. A fault exits with
// status 3, so a crash ends the run instead of hanging it.
#include "semihosting.hpp"

#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int controller_main();  // the application (main.cpp); C++ does not let code call main()
void Reset_Handler();
void Fault_Handler();
}

void Fault_Handler() {
  spart::embedded::write("spart-embedded: fault\n");
  spart::embedded::exit(3);
}

void Reset_Handler() {
  // CPACR: full access to coprocessors 10 and 11 (the FPU), before any floating-point code.
  volatile std::uint32_t& cpacr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  cpacr = cpacr | (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  spart::embedded::exit(controller_main());
}

// Initial stack pointer, reset, then NMI, HardFault, MemManage, BusFault, UsageFault.
__attribute__((section(".isr_vector"), used)) void* const vector_table[] = {
    &_estack,
    reinterpret_cast<void*>(&Reset_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
    reinterpret_cast<void*>(&Fault_Handler),
};
