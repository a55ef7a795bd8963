// Bare-metal controller image (Cortex-M7 in double, Cortex-M4F in float): runs the control
// loop of control_loop.hpp for loop_steps steps, reports through semihosting and exits with 0
// when its outcome matches the host's (expected.hpp, generated at build time) within the
// tolerance of its Scalar, 1 otherwise. Also reports the stack used by a control step, found
// by painting the free stack before the first step and looking for the deepest word changed.
#include "control_loop.hpp"
#include "expected.hpp"
#include "semihosting.hpp"

#include <cstdint>
#include <new>

#ifdef SPART_EMBEDDED_FLOAT
using Scalar = float;
// The host's float loop differs from its double loop by host_float_error (about 1e-5); the
// target's float rounds differently (fused multiply-adds): 2e-4 allows 10x with room (9.6e-6
// measured).
constexpr double tolerance = 2e-4;
static_assert(10 * spart::embedded::host_float_error <= tolerance, "the float tolerance no longer allows 10x the host's");
#else
using Scalar = double;
// Same IEEE double arithmetic as the host; only contraction to fused multiply-adds and libm's
// last bits differ, over 3000 RK4 steps of a stable closed loop (measured: 5e-15). 1e-12 leaves
// two orders of magnitude and still catches any real difference.
constexpr double tolerance = 1e-12;
#endif

extern "C" std::uint32_t _sstack, _estack;  // link.ld
constexpr std::uint32_t paint = 0xA5A5A5A5u;

namespace {

void paint_free_stack() {
  std::uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (volatile std::uint32_t* w = &_sstack; w < sp - 16; ++w) *w = paint;  // 64 bytes below sp left alone
}

std::uint32_t stack_top() {
  return reinterpret_cast<std::uintptr_t>(&_estack);
}

/// Bytes between the top of the stack and the deepest word no longer painted.
std::uint32_t stack_used() {
  const volatile std::uint32_t* w = &_sstack;
  while (*w == paint) ++w;
  return stack_top() - static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(w));
}

// The loop lives in static storage, built in place: no heap, and no destructor to register.
using Loop = spart::embedded::ControlLoop<Scalar, 4>;
alignas(Loop) unsigned char storage[sizeof(Loop)];

}  // namespace

extern "C" int controller_main() {  // called by Reset_Handler (startup.cpp)
  using spart::embedded::Text;
  auto* loop = new (storage) Loop(spart::embedded::nps_setup<Scalar>());
  paint_free_stack();
  loop->step();
  const std::uint32_t step_stack = stack_used();
  for (int k = 1; k < spart::embedded::loop_steps; ++k) loop->step();

  const auto got = spart::embedded::outcome(*loop);
  int worst_index = 0;
  const double worst = spart::embedded::largest_difference(got, spart::embedded::expected, worst_index);
  const bool stack_ok = _sstack == paint;  // the bottom word untouched: no overflow
  const bool match = loop->report().ok && worst <= tolerance && stack_ok;
  Text t;
  (t << "spart-embedded: " << (sizeof(Scalar) == 4 ? "float" : "double") << ", " << spart::embedded::loop_steps
     << " control steps, loop ok " << (loop->report().ok ? "yes" : "NO")).print();
  (t << "end-effector " << got.values[11] << " " << got.values[12] << " m, max path error "
     << got.values[14] << " m").print();
  (t << "largest difference from the host (double): " << worst << " (" << spart::embedded::outcome_names[worst_index]
     << "), tolerance " << tolerance).print();
  (t << "stack used by a control step: " << step_stack << " bytes" << (stack_ok ? "" : " (OVERFLOW)")).print();
  (t << "result: " << (match ? "MATCH" : "MISMATCH")).print();
  return match ? 0 : 1;
}
