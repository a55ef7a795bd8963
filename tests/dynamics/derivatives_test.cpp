// The derivatives of inverse and forward dynamics against independent routes: central finite
// differences in the tangent coordinates delta = [dtheta; dr0; dqm] (R0 <- R0 exp([dtheta x])),
// the library's own inverse and forward dynamics in Eigen's AutoDiffScalar, and the identities
// dtau/dudot = H, dudot/dtau = H^-1, dudot/dq = -H^-1 dtau/dq at udot = FD.
#include "../support/dynamics_cases.hpp"
#include "spart/dynamics/forward_dynamics_derivatives.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace spart::test::derivatives {
namespace {

using DynData = DynamicsData<double, Dynamic, Dynamic>;
using DerivData = DerivativesData<double, Dynamic, Dynamic>;
/// Every applied force fixed in its body (tau0's force in the base's frame).
constexpr ForceFrames kBodyFixed{ForceFrame::body, ForceFrame::body};

/// The configuration moved by delta = [dtheta; dr0; dqm] in the tangent coordinates.
struct Configuration {
  Eigen::Matrix3d R0;
  Eigen::Vector3d r0;
  Eigen::VectorXd qm;
};
Configuration moved(const State& s, const Eigen::VectorXd& delta) {
  const Eigen::Vector3d dtheta = delta.head<3>();
  Configuration c{s.R0, s.r0 + delta.segment<3>(3), s.qm + delta.tail(delta.size() - 6)};
  if (dtheta.norm() > 0) c.R0 = s.R0 * Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized()).toRotationMatrix();
  return c;
}

/// The kinematics at the configuration moved by delta, with velocities u.
Data kinematics_at(const DynamicsCase& dc, const Eigen::VectorXd& delta, const Eigen::VectorXd& u) {
  const Configuration c = moved(dc.state, delta);
  Data kin(dc.model);
  update_kinematics(dc.model, kin, c.R0, c.r0, c.qm, Vector6<double>(u.head<6>()), u.tail(dc.model.num_coordinates()));
  return kin;
}

/// [tau0; taum] of inverse dynamics at the configuration moved by delta and the given u, udot.
Eigen::VectorXd tau_at(const DynamicsCase& dc, const Eigen::VectorXd& delta, const Eigen::VectorXd& u,
                       const Eigen::VectorXd& udot, ForceFrames frames = {}) {
  const ModelXd& model = dc.model;
  const int nq = model.num_coordinates();
  Data kin = kinematics_at(dc, delta, u);
  DynData dyn(model);
  Vector6<double> tau0;
  Eigen::VectorXd taum;
  if (frames.all_inertial())
    inverse_dynamics(model, kin, dyn, Vector6<double>(udot.head<6>()), udot.tail(nq), dc.state.wF0, dc.state.wFm, tau0, taum);
  else
    inverse_dynamics(model, kin, dyn, frames, Vector6<double>(udot.head<6>()), udot.tail(nq), dc.state.wF0, dc.state.wFm, tau0,
                     taum);
  Eigen::VectorXd tau(6 + nq);
  tau << tau0, taum;
  return tau;
}

struct IdDerivatives {
  Eigen::MatrixXd dq, du, dudot;
  Eigen::VectorXd tau;
};
IdDerivatives id_derivatives(const DynamicsCase& dc, ForceFrames frames = {}) {
  const ModelXd& model = dc.model;
  Data kin = Motion{model, dc.state}.now();
  DynData dyn(model);
  DerivData work(model);
  IdDerivatives out;
  if (frames.all_inertial())
    inverse_dynamics_derivatives(model, kin, dyn, work, dc.state.u0dot, dc.state.umdot, dc.state.wF0, dc.state.wFm, out.dq,
                                 out.du, out.dudot);
  else
    inverse_dynamics_derivatives(model, kin, dyn, work, frames, dc.state.u0dot, dc.state.umdot, dc.state.wF0, dc.state.wFm,
                                 out.dq, out.du, out.dudot);
  out.tau = work.tau;
  return out;
}

// Central differences with step h: truncation h^2/6 |third derivative| and rounding
// eps |tau| / h, with |q|, |u| of order 1 and |tau| up to ~5e2; h = 1e-5 makes both ~1e-11
// relative to the largest entry. Measured worst: 1.1e-10. 1e-8 leaves a factor 90 and fails on
// any wrong term, which is off by O(1) of its entry (a dropped load term, a halved Coriolis
// factor: 20 to 40 failures).
constexpr double kDifferenceStep = 1e-5;
constexpr double kFiniteDifferenceRel = 1e-8;

TEST(InverseDynamicsDerivatives, AgainstFiniteDifferences) {
  for (const DynamicsCase& dc : dynamics_cases()) {
    const IdDerivatives d = id_derivatives(dc);
    const Motion motion{dc.model, dc.state};
    const Eigen::VectorXd u = motion.qdot(), udot = motion.qddot();
    const Eigen::Index nu = u.size();
    Eigen::MatrixXd dq(nu, nu), du(nu, nu);
    for (Eigen::Index k = 0; k < nu; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(nu);
      e(k) = kDifferenceStep;
      dq.col(k) = (tau_at(dc, e, u, udot) - tau_at(dc, -e, u, udot)) / (2 * kDifferenceStep);
      du.col(k) = (tau_at(dc, 0 * e, u + e, udot) - tau_at(dc, 0 * e, u - e, udot)) / (2 * kDifferenceStep);
    }
    const double scale_q = std::max(1.0, max_abs(dq)), scale_u = std::max(1.0, max_abs(du));
    EXPECT_LT(max_abs(d.dq - dq) / scale_q, kFiniteDifferenceRel) << dc.label << "\n" << d.dq << "\n\n" << dq;
    EXPECT_LT(max_abs(d.du - du) / scale_u, kFiniteDifferenceRel) << dc.label << "\n" << d.du << "\n\n" << du;
    EXPECT_LT(max_abs(d.tau - tau_at(dc, 0 * u, u, udot)), 1e-12 * std::max(1.0, d.tau.cwiseAbs().maxCoeff())) << dc.label;
  }
}

TEST(InverseDynamicsDerivatives, ByAccelerationIsH) {
  for (const DynamicsCase& dc : dynamics_cases()) {
    const IdDerivatives d = id_derivatives(dc);
    const Eigen::MatrixXd H = recursive_H(dc.model, Motion{dc.model, dc.state}.now());
    SPART_EXPECT_NEAR_REL(d.dudot, H, 1e-13, dc.label);
  }
}

/// udot = forward_dynamics at the configuration moved by delta and the given u and tau.
Eigen::VectorXd udot_at(const DynamicsCase& dc, const Eigen::VectorXd& delta, const Eigen::VectorXd& u,
                        const Eigen::VectorXd& tau, ForceFrames frames = {}) {
  const ModelXd& model = dc.model;
  const int nq = model.num_coordinates();
  Data kin = kinematics_at(dc, delta, u);
  DynData dyn(model);
  Vector6<double> u0dot;
  Eigen::VectorXd umdot;
  if (frames.all_inertial())
    EXPECT_TRUE(forward_dynamics(model, kin, dyn, Vector6<double>(tau.head<6>()), tau.tail(nq), dc.state.wF0, dc.state.wFm, u0dot, umdot));
  else
    EXPECT_TRUE(forward_dynamics(model, kin, dyn, frames, Vector6<double>(tau.head<6>()), tau.tail(nq), dc.state.wF0,
                                 dc.state.wFm, u0dot, umdot));
  Eigen::VectorXd udot(6 + nq);
  udot << u0dot, umdot;
  return udot;
}

struct FdDerivatives {
  Eigen::MatrixXd dq, du, dtau;
  Eigen::VectorXd udot;
};
FdDerivatives fd_derivatives(const DynamicsCase& dc, ForceFrames frames = {}) {
  const ModelXd& model = dc.model;
  Data kin = Motion{model, dc.state}.now();
  DynData dyn(model);
  DerivData work(model);
  FdDerivatives out;
  if (frames.all_inertial())
    EXPECT_TRUE(forward_dynamics_derivatives(model, kin, dyn, work, dc.state.tau0, dc.state.taum, dc.state.wF0, dc.state.wFm,
                                             out.dq, out.du, out.dtau))
        << dc.label;
  else
    EXPECT_TRUE(forward_dynamics_derivatives(model, kin, dyn, work, frames, dc.state.tau0, dc.state.taum, dc.state.wF0,
                                             dc.state.wFm, out.dq, out.du, out.dtau))
        << dc.label;
  out.udot = work.udot;
  return out;
}

Eigen::VectorXd generalized_forces(const State& s) {
  Eigen::VectorXd tau(6 + s.taum.size());
  tau << s.tau0, s.taum;
  return tau;
}

// As for inverse dynamics, relative to the largest entry; udot carries H^-1, so the rounding
// term grows with cond(H) (up to 2.8e4, kuka_iiwa). Measured worst: 2.6e-9 (dudot/du); 1e-7.
constexpr double kForwardFiniteDifferenceRel = 1e-7;

TEST(ForwardDynamicsDerivatives, AgainstFiniteDifferences) {
  for (const DynamicsCase& dc : dynamics_cases()) {
    const FdDerivatives d = fd_derivatives(dc);
    const Eigen::VectorXd u = Motion{dc.model, dc.state}.qdot(), tau = generalized_forces(dc.state);
    const Eigen::Index nu = u.size();
    Eigen::MatrixXd dq(nu, nu), du(nu, nu), dtau(nu, nu);
    for (Eigen::Index k = 0; k < nu; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(nu);
      e(k) = kDifferenceStep;
      dq.col(k) = (udot_at(dc, e, u, tau) - udot_at(dc, -e, u, tau)) / (2 * kDifferenceStep);
      du.col(k) = (udot_at(dc, 0 * e, u + e, tau) - udot_at(dc, 0 * e, u - e, tau)) / (2 * kDifferenceStep);
      dtau.col(k) = (udot_at(dc, 0 * e, u, tau + e) - udot_at(dc, 0 * e, u, tau - e)) / (2 * kDifferenceStep);
    }
    EXPECT_LT(max_abs(d.dq - dq) / std::max(1.0, max_abs(dq)), kForwardFiniteDifferenceRel) << dc.label;
    EXPECT_LT(max_abs(d.du - du) / std::max(1.0, max_abs(du)), kForwardFiniteDifferenceRel) << dc.label;
    EXPECT_LT(max_abs(d.dtau - dtau) / std::max(1.0, max_abs(dtau)), kForwardFiniteDifferenceRel) << dc.label;
    EXPECT_LT(max_abs(d.udot - udot_at(dc, 0 * u, u, tau)), 1e-12 * std::max(1.0, d.udot.cwiseAbs().maxCoeff())) << dc.label;
  }
}

// Free flight does not depend on where the system is, nor on a velocity all its bodies share:
// the columns of dr0 (dq's 3..5) and of the base's linear velocity (du's 3..5) are zero, exactly
// in the derivatives (forward_dynamics_derivatives and the linearization skip them) and to the
// finite-difference tolerance above in the differences (loads fixed in the inertial frame and
// in the bodies alike).
TEST(Derivatives, TranslationAndCommonVelocityColumnsAreZero) {
  for (const ForceFrames frames : {ForceFrames{}, kBodyFixed}) {
    for (const DynamicsCase& dc : dynamics_cases()) {
      const IdDerivatives id = id_derivatives(dc, frames);
      const FdDerivatives fd = fd_derivatives(dc, frames);
      const Motion motion{dc.model, dc.state};
      const Eigen::VectorXd u = motion.qdot(), udot = motion.qddot(), tau = generalized_forces(dc.state);
      const Eigen::Index nu = u.size();
      EXPECT_EQ(max_abs(id.dq.middleCols<3>(3)), 0.0) << dc.label;
      EXPECT_EQ(max_abs(id.du.middleCols<3>(3)), 0.0) << dc.label;
      EXPECT_EQ(max_abs(fd.dq.middleCols<3>(3)), 0.0) << dc.label;
      EXPECT_EQ(max_abs(fd.du.middleCols<3>(3)), 0.0) << dc.label;
      for (Eigen::Index k = 3; k < 6; ++k) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(nu);
        e(k) = kDifferenceStep;
        const Eigen::VectorXd dtau_dr = (tau_at(dc, e, u, udot, frames) - tau_at(dc, -e, u, udot, frames)) / (2 * kDifferenceStep);
        const Eigen::VectorXd dtau_dv =
            (tau_at(dc, 0 * e, u + e, udot, frames) - tau_at(dc, 0 * e, u - e, udot, frames)) / (2 * kDifferenceStep);
        const Eigen::VectorXd dudot_dr = (udot_at(dc, e, u, tau, frames) - udot_at(dc, -e, u, tau, frames)) / (2 * kDifferenceStep);
        const Eigen::VectorXd dudot_dv =
            (udot_at(dc, 0 * e, u + e, tau, frames) - udot_at(dc, 0 * e, u - e, tau, frames)) / (2 * kDifferenceStep);
        EXPECT_LT(max_abs(dtau_dr) / std::max(1.0, max_abs(id.dq)), kFiniteDifferenceRel) << dc.label << " column " << k;
        EXPECT_LT(max_abs(dtau_dv) / std::max(1.0, max_abs(id.du)), kFiniteDifferenceRel) << dc.label << " column " << k;
        EXPECT_LT(max_abs(dudot_dr) / std::max(1.0, max_abs(fd.dq)), kForwardFiniteDifferenceRel) << dc.label << " column " << k;
        EXPECT_LT(max_abs(dudot_dv) / std::max(1.0, max_abs(fd.du)), kForwardFiniteDifferenceRel) << dc.label << " column " << k;
      }
    }
  }
}

// The identities through other routes: dudot/dtau against H from the composite-body recursion,
// and dudot/dq, dudot/du against Cholesky solves of H with inverse dynamics' derivatives at
// udot = FD. Each rounds through a solve: cond(H) eps, as kSolveRel in inverse_inertia_test.cpp.
constexpr double kSolveRel = 1e-11;

TEST(ForwardDynamicsDerivatives, AreMinusHInverseTimesInverseDynamicsDerivatives) {
  for (const DynamicsCase& dc : dynamics_cases()) {
    const FdDerivatives d = fd_derivatives(dc);
    const Eigen::MatrixXd H = recursive_H(dc.model, Motion{dc.model, dc.state}.now());
    const Eigen::Index nu = H.rows();
    EXPECT_LT(max_abs(d.dtau * H - Eigen::MatrixXd::Identity(nu, nu)), kSolveRel) << dc.label;
    DynamicsCase at_fd = dc;
    at_fd.state.u0dot = d.udot.head<6>();
    at_fd.state.umdot = d.udot.tail(nu - 6);
    const IdDerivatives id = id_derivatives(at_fd);
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    SPART_EXPECT_NEAR_REL(d.dq, Eigen::MatrixXd(-llt.solve(id.dq)), kSolveRel, dc.label + " dq");
    SPART_EXPECT_NEAR_REL(d.du, Eigen::MatrixXd(-llt.solve(id.du)), kSolveRel, dc.label + " du");
  }
}

// --- The library's own inverse and forward dynamics in AutoDiffScalar --------------------------
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using VectorAD = Eigen::Matrix<AD, Dynamic, 1>;

/// x with derivative seeds: entry i has d/d(variable first + i) = 1 out of `count`.
VectorAD seeded(const Eigen::VectorXd& x, int first, int count) {
  VectorAD out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out(i) = AD(x(i), count, first + static_cast<int>(i));
  return out;
}
/// The configuration moved by the seeded delta, to first order (all a derivative at 0 needs):
/// R0 (1 + [dtheta x]).
struct ConfigurationAD {
  Matrix3<AD> R0;
  Vector3<AD> r0;
  VectorAD qm;
};
ConfigurationAD moved_ad(const State& s, const VectorAD& delta) {
  const Vector3<AD> dtheta = delta.head<3>();
  ConfigurationAD c;
  c.R0 = s.R0.cast<AD>() * (Matrix3<AD>::Identity() + skew(dtheta));
  c.r0 = s.r0.cast<AD>() + delta.segment<3>(3);
  c.qm = s.qm.cast<AD>() + delta.tail(delta.size() - 6);
  return c;
}
Eigen::MatrixXd jacobian_of(const VectorAD& y, int count) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(y.size(), count);
  for (Eigen::Index r = 0; r < y.size(); ++r)
    if (y(r).derivatives().size() == count) J.row(r) = y(r).derivatives().transpose();
  return J;
}

/// [dtau/dq, dtau/du, dtau/dudot] of inverse dynamics in AutoDiffScalar.
Eigen::MatrixXd id_jacobian_by_autodiff(const DynamicsCase& dc, ForceFrames frames = {}) {
  const int nq = dc.model.num_coordinates(), nu = 6 + nq, count = 3 * nu;
  const ModelX<AD> model = dc.model.cast<AD>();
  const Motion motion{dc.model, dc.state};
  const VectorAD delta = seeded(Eigen::VectorXd::Zero(nu), 0, count);
  const VectorAD u = seeded(motion.qdot(), nu, count), udot = seeded(motion.qddot(), 2 * nu, count);
  const ConfigurationAD c = moved_ad(dc.state, delta);
  KinematicsData<AD, Dynamic, Dynamic> kin(model);
  DynamicsData<AD, Dynamic, Dynamic> dyn(model);
  update_kinematics(model, kin, c.R0, c.r0, c.qm, Vector6<AD>(u.head<6>()), u.tail(nq));
  Vector6<AD> tau0;
  VectorAD taum;
  inverse_dynamics(model, kin, dyn, frames, Vector6<AD>(udot.head<6>()), udot.tail(nq), dc.state.wF0.cast<AD>(),
                   Eigen::Matrix<AD, 6, Dynamic>(dc.state.wFm.cast<AD>()), tau0, taum);
  VectorAD tau(nu);
  tau << tau0, taum;
  return jacobian_of(tau, count);
}

/// [dudot/dq, dudot/du, dudot/dtau] of forward dynamics in AutoDiffScalar.
Eigen::MatrixXd fd_jacobian_by_autodiff(const DynamicsCase& dc, ForceFrames frames = {}) {
  const int nq = dc.model.num_coordinates(), nu = 6 + nq, count = 3 * nu;
  const ModelX<AD> model = dc.model.cast<AD>();
  const VectorAD delta = seeded(Eigen::VectorXd::Zero(nu), 0, count);
  const VectorAD u = seeded(Motion{dc.model, dc.state}.qdot(), nu, count);
  const VectorAD tau = seeded(generalized_forces(dc.state), 2 * nu, count);
  const ConfigurationAD c = moved_ad(dc.state, delta);
  KinematicsData<AD, Dynamic, Dynamic> kin(model);
  DynamicsData<AD, Dynamic, Dynamic> dyn(model);
  update_kinematics(model, kin, c.R0, c.r0, c.qm, Vector6<AD>(u.head<6>()), u.tail(nq));
  Vector6<AD> u0dot;
  VectorAD umdot;
  EXPECT_TRUE(forward_dynamics(model, kin, dyn, frames, Vector6<AD>(tau.head<6>()), tau.tail(nq), dc.state.wF0.cast<AD>(),
                               Eigen::Matrix<AD, 6, Dynamic>(dc.state.wFm.cast<AD>()), u0dot, umdot));
  VectorAD udot(nu);
  udot << u0dot, umdot;
  return jacobian_of(udot, count);
}

// AutoDiffScalar carries exact first derivatives through the same operations, so the two
// routes differ by rounding only: in inverse dynamics a few eps times the entries' size
// (measured worst 1e-15 relative to the largest entry), in forward dynamics cond(H) eps as for
// the solves above (worst case 2.8e4 x 2.2e-16 = 6e-12; measured 1e-14): kSolveRel's 1e-11.
constexpr double kAutoDiffRel = kSolveRel;

TEST(InverseDynamicsDerivatives, AgainstAutoDiff) {
  for (const DynamicsCase& dc : dynamics_cases()) {
    const IdDerivatives d = id_derivatives(dc);
    const Eigen::MatrixXd J = id_jacobian_by_autodiff(dc);
    const Eigen::Index nu = d.dq.rows();
    Eigen::MatrixXd ours(nu, 3 * nu);
    ours << d.dq, d.du, d.dudot;
    EXPECT_LT(max_abs(ours - J) / std::max(1.0, max_abs(J)), kAutoDiffRel) << dc.label;
  }
}

TEST(ForwardDynamicsDerivatives, AgainstAutoDiff) {
  for (const DynamicsCase& dc : dynamics_cases()) {
    const FdDerivatives d = fd_derivatives(dc);
    const Eigen::MatrixXd J = fd_jacobian_by_autodiff(dc);
    const Eigen::Index nu = d.dq.rows();
    Eigen::MatrixXd ours(nu, 3 * nu);
    ours << d.dq, d.du, d.dtau;
    EXPECT_LT(max_abs(ours - J) / std::max(1.0, max_abs(J)), kAutoDiffRel) << dc.label;
  }
}

TEST(ForwardDynamicsDerivatives, FloatingBaseDropsTheBaseForceColumns) {
  // tau0 = 0 and not an input: udot's dependence on taum is H^-1's last n columns (checked
  // here against central differences in taum alone, at tau0 = 0).
  for (const DynamicsCase& dc : dynamics_cases()) {
    DynamicsCase floating = dc;
    floating.state.tau0.setZero();
    const FdDerivatives d = fd_derivatives(floating);
    const Eigen::Index nq = dc.model.num_coordinates();
    const Eigen::VectorXd u = Motion{dc.model, dc.state}.qdot();
    Eigen::VectorXd tau = generalized_forces(floating.state);
    Eigen::MatrixXd dtaum(6 + nq, nq);
    for (Eigen::Index k = 0; k < nq; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(6 + nq);
      e(6 + k) = kDifferenceStep;
      dtaum.col(k) = (udot_at(floating, 0 * e, u, tau + e) - udot_at(floating, 0 * e, u, tau - e)) / (2 * kDifferenceStep);
    }
    EXPECT_LT(max_abs(d.dtau.rightCols(nq) - dtaum) / std::max(1.0, max_abs(dtaum)), kForwardFiniteDifferenceRel) << dc.label;
  }
}

TEST(ForwardDynamicsDerivatives, CoordinatesOutOfBodyOrder) {
  // Coordinates numbered backwards take H^-1's column-by-column route after forward dynamics:
  // the derivatives are those of body order, permuted (rows and columns of the joints).
  std::mt19937 rng(23);
  for (const std::vector<int>& parents : {std::vector<int>{0, 1, 2, 3, 4}, std::vector<int>{0, 1, 2, 3, 2, 5, 6, 3}}) {
    const ModelXd forward = random_tree(parents, rng, JointMix::mixed);
    ModelXd backward = forward;
    const int nq = forward.num_coordinates();
    for (int i = 1; i <= backward.num_links(); ++i)
      if (forward.body(i).coordinate >= 0) backward.edit_body(i).coordinate = nq - 1 - forward.body(i).coordinate;
    backward.record_shapes();
    ASSERT_TRUE(validate(backward, ValidationOptions{true}).ok());  // the strict check, as random_tree builds
    const State s = random_state(rng, nq, forward.num_links());
    State s_backward = s;
    s_backward.qm = s.qm.reverse();
    s_backward.um = s.um.reverse();
    s_backward.umdot = s.umdot.reverse();
    s_backward.taum = s.taum.reverse();
    const FdDerivatives in_order = fd_derivatives(DynamicsCase{"forward", forward, s});
    const FdDerivatives reversed = fd_derivatives(DynamicsCase{"backward", backward, s_backward});
    Eigen::PermutationMatrix<Eigen::Dynamic> reverse(6 + nq);
    for (int i = 0; i < 6 + nq; ++i) reverse.indices()(i) = i < 6 ? i : 6 + nq - 1 - (i - 6);
    SPART_EXPECT_NEAR_REL(reversed.dq, Eigen::MatrixXd(reverse.transpose() * in_order.dq * reverse), kSolveRel, "dq");
    SPART_EXPECT_NEAR_REL(reversed.du, Eigen::MatrixXd(reverse.transpose() * in_order.du * reverse), kSolveRel, "du");
    SPART_EXPECT_NEAR_REL(reversed.dtau, Eigen::MatrixXd(reverse.transpose() * in_order.dtau * reverse), kSolveRel, "dtau");
  }
}

/// The fixed-size derivatives (loops bounded at compile time) against the runtime-sized ones.
template <int N, int NB>
void expect_fixed_size_matches(const ModelXd& model, const State& s, const std::string& label) {
  const auto fixed = resize_model<N, NB>(model);
  ASSERT_TRUE(fixed.ok()) << label;
  KinematicsData<double, N, NB> kin;
  DynamicsData<double, N, NB> dyn;
  DerivativesData<double, N, NB> work;
  update_kinematics(fixed.value, kin, s.R0, s.r0, VectorN<double, N>(s.qm), s.u0, VectorN<double, N>(s.um));
  JointSpaceMatrix<double, N> dq, du, dtau;
  const Eigen::Matrix<double, 6, NB> wFm = s.wFm;
  EXPECT_TRUE(forward_dynamics_derivatives(fixed.value, kin, dyn, work, s.tau0, VectorN<double, N>(s.taum), s.wF0, wFm,
                                           dq, du, dtau))
      << label;
  const FdDerivatives runtime = fd_derivatives(DynamicsCase{label, model, s});
  // the same operations in the same order, up to how Eigen vectorizes fixed-size products
  SPART_EXPECT_NEAR_REL(dq, runtime.dq, 1e-12, label + " dq");
  SPART_EXPECT_NEAR_REL(du, runtime.du, 1e-12, label + " du");
  SPART_EXPECT_NEAR_REL(dtau, runtime.dtau, 1e-12, label + " dtau");
  SPART_EXPECT_NEAR_REL(work.dtau_dq, id_derivatives(DynamicsCase{label, model, [&] {
                                        State at = s;
                                        at.u0dot = runtime.udot.head<6>();
                                        at.umdot = runtime.udot.tail(N);
                                        return at;
                                      }()}).dq,
                        1e-12, label + " dtau/dq");
}

TEST(ForwardDynamicsDerivatives, FixedSizeEqualsRuntimeSized) {
  std::mt19937 rng(12);
  for (const auto& t : topologies()) {
    const ModelXd m = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    const State s = random_state(rng, m.num_coordinates(), m.num_links());
    if (std::string(t.name) == "serial7") expect_fixed_size_matches<7, 7>(m, s, t.name);
    if (std::string(t.name) == "serial_with_fixed_joints") expect_fixed_size_matches<4, 6>(m, s, t.name);
  }
}


// --- Forces fixed in their bodies ------------------------------------------------------------

/// The case's forces read as fixed in their bodies, turned by hand into inertial components at
/// its configuration (R0 for tau0's force and wF0, R_i for link i's wrench).
State turned_to_inertial(const DynamicsCase& dc) {
  const Data kin = Motion{dc.model, dc.state}.now();
  State turned = dc.state;
  turned.tau0.tail<3>() = kin.R[0] * dc.state.tau0.tail<3>();
  turned.wF0.head<3>() = kin.R[0] * dc.state.wF0.head<3>();
  turned.wF0.tail<3>() = kin.R[0] * dc.state.wF0.tail<3>();
  for (int i = 1; i <= dc.model.num_links(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    turned.wFm.col(i - 1).head<3>() = kin.R[k] * dc.state.wFm.col(i - 1).head<3>();
    turned.wFm.col(i - 1).tail<3>() = kin.R[k] * dc.state.wFm.col(i - 1).tail<3>();
  }
  return turned;
}

TEST(BodyFixedForces, AreTheInertialOnesTurnedByTheBodies) {
  // forward and inverse dynamics with body-fixed forces against the inertial calls on the
  // forces turned by hand: the same operations after the turn, so equal to round-off of the
  // turn (a few eps of the entries)
  for (const DynamicsCase& dc : dynamics_cases()) {
    const Data kin = Motion{dc.model, dc.state}.now();
    const State turned = turned_to_inertial(dc);
    const DynamicsCase inertial{dc.label, dc.model, turned};
    const Eigen::VectorXd u = Motion{dc.model, dc.state}.qdot(), zero = Eigen::VectorXd::Zero(u.size());
    const Eigen::VectorXd udot = udot_at(dc, zero, u, generalized_forces(dc.state), kBodyFixed);
    SPART_EXPECT_NEAR_REL(udot, udot_at(inertial, zero, u, generalized_forces(turned)), 1e-12, dc.label);
    // inverse dynamics returns tau0's force in the base frame: R0^T of the inertial one
    Eigen::VectorXd tau = tau_at(inertial, zero, u, udot);
    tau.segment<3>(3) = kin.R[0].transpose() * Eigen::Vector3d(tau.segment<3>(3));
    SPART_EXPECT_NEAR_REL(tau_at(dc, zero, u, udot, kBodyFixed), tau, 1e-12, dc.label);
    // and it inverts forward dynamics: FD(ID(udot)) = udot, cond(H) eps as kSolveRel
    SPART_EXPECT_NEAR_REL(udot_at(dc, zero, u, tau_at(dc, zero, u, udot, kBodyFixed), kBodyFixed), udot, kSolveRel, dc.label);
  }
}

TEST(BodyFixedForces, DerivativesAgainstAutoDiff) {
  // the AutoDiffScalar routes turn the forces with the seeded rotations, so they carry the
  // extra terms of forces that turn with their bodies; tolerance as for the inertial forces
  for (const DynamicsCase& dc : dynamics_cases()) {
    const IdDerivatives id = id_derivatives(dc, kBodyFixed);
    const FdDerivatives fd = fd_derivatives(dc, kBodyFixed);
    const Eigen::Index nu = id.dq.rows();
    Eigen::MatrixXd ours(nu, 3 * nu);
    ours << id.dq, id.du, id.dudot;
    const Eigen::MatrixXd J_id = id_jacobian_by_autodiff(dc, kBodyFixed);
    EXPECT_LT(max_abs(ours - J_id) / std::max(1.0, max_abs(J_id)), kAutoDiffRel) << dc.label;
    ours << fd.dq, fd.du, fd.dtau;
    const Eigen::MatrixXd J_fd = fd_jacobian_by_autodiff(dc, kBodyFixed);
    EXPECT_LT(max_abs(ours - J_fd) / std::max(1.0, max_abs(J_fd)), kAutoDiffRel) << dc.label;
    // the same forces held inertially (turned by hand at this configuration) have the same
    // accelerations but not the same derivatives: the difference is the turning terms, O(1)
    const FdDerivatives held = fd_derivatives(DynamicsCase{dc.label, dc.model, turned_to_inertial(dc)});
    EXPECT_LT(max_abs(fd.udot - held.udot), kSolveRel * std::max(1.0, max_abs(held.udot))) << dc.label;
    EXPECT_GT(max_abs(fd.dq - held.dq) / std::max(1.0, max_abs(J_fd)), 1e3 * kAutoDiffRel) << dc.label;
  }
}

TEST(BodyFixedForces, DerivativesAlongATrajectoryAgainstFiniteDifferences) {
  // states along 0.5 s of the plant driven by body-fixed base thrust, body-fixed wrenches and
  // joint torques (each mixture of frames: base force only, wrenches only, both); at each
  // state the forward- and inverse-dynamics derivatives against central differences, with the
  // tolerances of the inertial tests above
  std::mt19937 rng(41);
  for (const auto& t : {topologies().front(), topologies().back()}) {
    const ModelXd model = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    State s = random_state(rng, model.num_coordinates(), model.num_links());
    for (const ForceFrames frames : {ForceFrames{ForceFrame::body, ForceFrame::inertial},
                                     ForceFrames{ForceFrame::inertial, ForceFrame::body}, kBodyFixed}) {
      FloatingBasePlant<double, Dynamic, Dynamic> plant(model);
      auto x = plant_state(s);
      auto forces = plant_forces(model, s);
      forces.frames = frames;
      for (int step = 0; step < 5; ++step) {
        for (int k = 0; k < 10; ++k) ASSERT_TRUE(plant.step(model, x, 0.01, forces)) << t.name;
        State at = s;
        at.R0 = x.base_rotation();
        at.r0 = x.base_position;
        at.qm = x.joint_positions;
        at.u0 = x.base_velocity;
        at.um = x.joint_rates;
        const DynamicsCase dc{std::string(t.name) + " step " + std::to_string(step), model, at};
        const FdDerivatives d = fd_derivatives(dc, frames);
        const IdDerivatives id = id_derivatives(DynamicsCase{dc.label, model, [&] {
                                                  State a = at;
                                                  a.u0dot = d.udot.head<6>();
                                                  a.umdot = d.udot.tail(d.udot.size() - 6);
                                                  return a;
                                                }()},
                                                frames);
        const Eigen::VectorXd u = Motion{model, at}.qdot(), tau = generalized_forces(at), udot = d.udot;
        const Eigen::Index nu = u.size();
        Eigen::MatrixXd dq(nu, nu), dtau(nu, nu), dtau_dq(nu, nu);
        for (Eigen::Index c = 0; c < nu; ++c) {
          Eigen::VectorXd e = Eigen::VectorXd::Zero(nu);
          e(c) = kDifferenceStep;
          dq.col(c) = (udot_at(dc, e, u, tau, frames) - udot_at(dc, -e, u, tau, frames)) / (2 * kDifferenceStep);
          dtau.col(c) = (udot_at(dc, 0 * e, u, tau + e, frames) - udot_at(dc, 0 * e, u, tau - e, frames)) / (2 * kDifferenceStep);
          dtau_dq.col(c) = (tau_at(dc, e, u, udot, frames) - tau_at(dc, -e, u, udot, frames)) / (2 * kDifferenceStep);
        }
        EXPECT_LT(max_abs(d.dq - dq) / std::max(1.0, max_abs(dq)), kForwardFiniteDifferenceRel) << dc.label;
        EXPECT_LT(max_abs(d.dtau - dtau) / std::max(1.0, max_abs(dtau)), kForwardFiniteDifferenceRel) << dc.label;
        EXPECT_LT(max_abs(id.dq - dtau_dq) / std::max(1.0, max_abs(dtau_dq)), kFiniteDifferenceRel) << dc.label;
      }
    }
  }
}

}  // namespace
}  // namespace spart::test::derivatives
