// Instruction counts on the emulated core (docs/embedded.md, "Cost on the target"): QEMU runs
// this image with -icount shift=6, so every instruction advances the virtual clock by 64 ns and
// SysTick (processor clock, 25 MHz on the mps2 boards) by 1.6 ticks. The image calibrates that
// ratio on a loop of known length, then counts one call of each algorithm between two SysTick
// reads, for the NPS arm (4 joints) and a 7-joint arm on a floating base, in its Scalar (double
// on the M7, float on the M4F). Exact to about one instruction; repeatable run to run.
#include "control_loop.hpp"
#include "board.hpp"
#include "semihosting.hpp"

#include <cstdint>
#include <new>

#ifdef SPART_EMBEDDED_FLOAT
using Scalar = float;
#else
using Scalar = double;
#endif

namespace {

using spart::embedded::reg;
constexpr std::uint32_t syst_csr = 0xE000E010u, syst_rvr = 0xE000E014u, syst_cvr = 0xE000E018u;

inline std::uint32_t now() { return reg(syst_cvr); }  // counts down, 24 bits
inline std::uint32_t ticks(std::uint32_t start, std::uint32_t end) { return (start - end) & 0xFFFFFFu; }

std::uint32_t overhead = 0;    // ticks of two reads with nothing between
double ticks_per_instruction = 0;

/// Ticks of 2n instructions (a subs/bne loop).
std::uint32_t known_loop(int n) {
  const std::uint32_t a = now();
  spart::embedded::spin(static_cast<std::uint32_t>(n));
  const std::uint32_t b = now();
  return ticks(a, b) - overhead;
}

bool counts_ok = true;  // every measured call well inside the 24-bit counter

template <class F>
long count(F&& f) {
  const std::uint32_t a = now();
  f();
  const std::uint32_t b = now();
  const std::uint32_t t = ticks(a, b);
  if (t >= (1u << 23)) counts_ok = false;  // could have wrapped
  return static_cast<long>(static_cast<double>(t - overhead) / ticks_per_instruction + 0.5);
}

template <int N>
spart::embedded::LoopSetup<Scalar, N> setup() {
  if constexpr (N == 4) return spart::embedded::nps_setup<Scalar>();
  else return spart::embedded::seven_joint_setup<Scalar>();
}

template <int N>
bool measure(const char* name, unsigned char* storage) {
  using Loop = spart::embedded::ControlLoop<Scalar, N>;
  auto* loop = new (storage) Loop(setup<N>());
  for (int k = 0; k < 20; ++k) loop->step();  // a moving state, not the start at rest
  const auto& model = loop->model();
  auto& kin = loop->kinematics();
  auto& dyn = loop->dynamics();
  const auto& x = loop->state();
  spart::Vector6<Scalar> u0dot, tau0 = spart::Vector6<Scalar>::Zero(), wF0 = spart::Vector6<Scalar>::Zero();
  spart::VectorN<Scalar, N> qddot, taum = spart::VectorN<Scalar, N>::Constant(Scalar(0.5));
  const spart::Matrix6N<Scalar, N> wFm = spart::Matrix6N<Scalar, N>::Zero();
  Eigen::Matrix<Scalar, 6 + N, 6 + N> H;
  spart::Vector6<Scalar> base_force;
  spart::VectorN<Scalar, N> joint_force;
  const spart::Vector6<Scalar> u0dot_des = spart::Vector6<Scalar>::Constant(Scalar(0.1));
  const spart::VectorN<Scalar, N> qddot_des = spart::VectorN<Scalar, N>::Constant(Scalar(0.2));

  const long kinematics = count([&] {
    spart::update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                             x.joint_rates);
  });
  const long fd = count([&] { spart::forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, u0dot, qddot); });
  const long id = count([&] { spart::inverse_dynamics(model, kin, dyn, u0dot_des, qddot_des, wF0, wFm, base_force, joint_force); });
  const long h = count([&] { spart::generalized_inertia(model, kin, dyn, H); });
  const long control = count([&] {  // a whole control step: sense, then control
    loop->sense();
    loop->control();
  });
  const long plant = count([&] { loop->plant_step(); });
  spart::embedded::Text t;
  (t << "| " << name << " | " << (sizeof(Scalar) == 4 ? "float" : "double") << " | " << kinematics << " | " << fd << " | "
     << id << " | " << h << " | " << control << " | " << plant << " | " << control + 10 * plant << " |").print();
  return loop->report().ok;
}

alignas(spart::embedded::ControlLoop<Scalar, 7>) unsigned char storage[sizeof(spart::embedded::ControlLoop<Scalar, 7>)];

}  // namespace

extern "C" int controller_main() {
  reg(syst_rvr) = 0xFFFFFFu;
  reg(syst_cvr) = 0;
  reg(syst_csr) = 5u;  // enable, processor clock, no interrupt
  const std::uint32_t a = now(), b = now();
  overhead = ticks(a, b);
  ticks_per_instruction = static_cast<double>(known_loop(100000)) / 200000.0;
  spart::embedded::Text t;
  (t << "calibration: " << ticks_per_instruction << " SysTick ticks per instruction (overhead " << overhead
     << " ticks)").print();
  const double off = ticks_per_instruction - 1.6;
  if (!(off < 1e-4 && off > -1e-4)) {
    (t << "run this image with -icount shift=6 (ticks per instruction must be 1.6)").print();
    return 2;
  }
  (t << "| arm | scalar | kinematics + velocities | forward dynamics | inverse dynamics | H | control step | plant step (RK4) | control period with 10 plant steps |").print();
  const bool ok4 = measure<4>("NPS arm, 4 joints", storage);
  const bool ok7 = measure<7>("7-joint arm", storage);
  if (!ok4 || !ok7 || !counts_ok) {
    (t << "a loop failed or a count could have wrapped: the figures are not valid").print();
    return 1;
  }
  return 0;
}
