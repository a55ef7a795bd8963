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

/// The workspaces and outputs of the derivatives (tens of KiB: static storage, not the stack).
template <int N>
struct DerivativeWork {
  static constexpr int NX = spart::state_tangent_size(N);
  spart::InverseInertiaData<Scalar, N> inverse;
  spart::DerivativesData<Scalar, N> derivatives;
  spart::StepLinearizationData<Scalar, N> linearization;
  spart::JointSpaceMatrix<Scalar, N> Hinv, dq, du, dx;
  Eigen::Matrix<Scalar, NX, NX> A;
  Eigen::Matrix<Scalar, NX, 6 + N> B;
  typename spart::FloatingBasePlant<Scalar, N>::State x_next;
  typename spart::FloatingBasePlant<Scalar, N>::Forces forces;
};
alignas(DerivativeWork<7>) unsigned char derivative_storage[sizeof(DerivativeWork<7>)];

/// H^-1, the inverse- and forward-dynamics derivatives and the RK4 step's linearization.
template <int N>
bool measure_derivatives(const char* name, unsigned char* loop_storage) {
  using Loop = spart::embedded::ControlLoop<Scalar, N>;
  auto* loop = new (loop_storage) Loop(setup<N>());
  for (int k = 0; k < 20; ++k) loop->step();
  auto* w = new (derivative_storage) DerivativeWork<N>();
  const auto& model = loop->model();
  auto& kin = loop->kinematics();
  auto& dyn = loop->dynamics();
  const auto& x = loop->state();
  const spart::Vector6<Scalar> tau0 = spart::Vector6<Scalar>::Zero(), wF0 = tau0;
  const spart::VectorN<Scalar, N> taum = spart::VectorN<Scalar, N>::Constant(Scalar(0.5));
  const spart::Matrix6N<Scalar, N> wFm = spart::Matrix6N<Scalar, N>::Zero();
  const spart::Vector6<Scalar> u0dot = spart::Vector6<Scalar>::Constant(Scalar(0.1));
  const spart::VectorN<Scalar, N> qddot = spart::VectorN<Scalar, N>::Constant(Scalar(0.2));
  w->forces.joints = taum;
  spart::update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                           x.joint_rates);
  bool ok = true;
  const long hinv = count([&] { ok = spart::inverse_generalized_inertia(model, kin, dyn, w->inverse, w->Hinv) && ok; });
  const long id = count([&] {
    spart::inverse_dynamics_derivatives(model, kin, dyn, w->derivatives, u0dot, qddot, wF0, wFm, w->dq, w->du, w->dx);
  });
  const long fd = count([&] {
    ok = spart::forward_dynamics_derivatives(model, kin, dyn, w->derivatives, tau0, taum, wF0, wFm, w->dq, w->du, w->dx) && ok;
  });
  const Scalar h = loop->control_period() / Scalar(Loop::plant_steps_per_control);
  const long linearize = count([&] {
    ok = spart::linearize_step(model, w->linearization, x, h, w->forces, spart::StepIntegrator::rk4, w->x_next, w->A, w->B) &&
         ok;
  });
  spart::embedded::Text t;
  (t << "| " << name << " | " << (sizeof(Scalar) == 4 ? "float" : "double") << " | " << hinv << " | " << id << " | " << fd
     << " | " << linearize << " |").print();
  return ok && w->A.allFinite() && loop->report().ok;
}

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
  (t << "| arm | scalar | H^-1 | ID derivatives | FD derivatives | linearized plant step (RK4) |").print();
  const bool ok4d = measure_derivatives<4>("NPS arm, 4 joints", storage);
  const bool ok7d = measure_derivatives<7>("7-joint arm", storage);
  if (!ok4 || !ok7 || !ok4d || !ok7d || !counts_ok) {
    (t << "a loop failed or a count could have wrapped: the figures are not valid").print();
    return 1;
  }
  return 0;
}
