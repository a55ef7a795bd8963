// Register access and a loop of known length, shared by the Cortex-M images.
#pragma once

#include <cstdint>

namespace spart::embedded {

/// A memory-mapped register.
inline volatile std::uint32_t& reg(std::uint32_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// 2n instructions (a subs/bne loop), n >= 1: a known amount of work to calibrate a timer
/// against, or to stand in for more work in a job.
inline void spin(std::uint32_t n) {
  __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

}  // namespace spart::embedded
