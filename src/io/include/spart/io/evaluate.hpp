// spart/io/evaluate.hpp - every kinematic and dynamic quantity of one state in SPART's names and
// layout (as in the `outputs` of SPART's reference files), for any model type, and the state
// and outputs as JSON (host side: `spart eval`, and the tests that compare with SPART).
#pragma once

#include "spart/io/robot_json.hpp"
#include "spart/spart.hpp"

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace spart::io {

/// A state in SPART's conventions, with the loads of the dynamics calls: wF0 and wFm
/// (6 x n_links) wrenches at the CoMs, inertial; tau0, taum generalized forces.
struct Inputs {
  Eigen::Matrix3d R0;
  Eigen::Vector3d r0;
  Eigen::VectorXd qm, um, umdot;
  Vector6<double> u0, u0dot;
  Vector6<double> wF0 = Vector6<double>::Zero(), tau0 = Vector6<double>::Zero();
  Eigen::MatrixXd wFm;
  Eigen::VectorXd taum;
};

/// Outputs keyed by SPART name; 3-D arrays (RJ, RL, Im) as a list of matrices.
struct Outputs {
  std::map<std::string, Eigen::MatrixXd> mat;
  std::map<std::string, std::vector<Eigen::MatrixXd>> stacks;
};

template <class Model>
Outputs evaluate_kinematics(const Model& model, const Inputs& s) {
  using Scalar = typename Model::Scalar;
  constexpr int N = Model::N, NB = Model::NB;
  KinematicsData<Scalar, N, NB> data(model);
  const Matrix3<Scalar> R0 = s.R0.cast<Scalar>();
  const Vector3<Scalar> r0 = s.r0.cast<Scalar>();
  const VectorN<Scalar, N> qm = s.qm.cast<Scalar>(), um = s.um.cast<Scalar>(), umdot = s.umdot.cast<Scalar>();
  const Vector6<Scalar> u0 = s.u0.cast<Scalar>(), u0dot = s.u0dot.cast<Scalar>();
  forward_kinematics(model, data, R0, r0, qm);
  link_inertias(model, data);
  velocities(model, data, u0, um);
  accelerations(model, data, u0dot, umdot);

  const int n = model.num_links(), nq = model.num_coordinates();
  Outputs o;
  auto& m = o.mat;
  for (const char* k : {"rJ", "rL", "e", "g"}) m[k] = Eigen::MatrixXd::Zero(3, n);
  m["tL"] = Eigen::MatrixXd::Zero(6, n);
  m["tLdot"] = Eigen::MatrixXd::Zero(6, n);
  m["pm"] = Eigen::MatrixXd::Zero(6, n);
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    o.stacks["RJ"].push_back(data.R_joint[k].template cast<double>());
    o.stacks["RL"].push_back(data.R[k].template cast<double>());
    o.stacks["Im"].push_back(data.inertia[k].template cast<double>());
    m["rJ"].col(i - 1) = data.r_joint[k].template cast<double>();
    m["rL"].col(i - 1) = data.r[k].template cast<double>();
    m["e"].col(i - 1) = data.axis[k].template cast<double>();
    m["g"].col(i - 1) = data.joint_to_com[k].template cast<double>();
    m["tL"].col(i - 1) = data.twist[k].template cast<double>();
    m["tLdot"].col(i - 1) = data.twist_rate[k].template cast<double>();
    m["pm"].col(i - 1) = joint_twist_vector(model, data, i).template cast<double>();
  }
  m["t0"] = data.twist[0].template cast<double>();
  m["t0dot"] = data.twist_rate[0].template cast<double>();
  m["I0"] = data.inertia[0].template cast<double>();
  m["P0"] = base_twist_matrix(data).template cast<double>();
  m["r_com"] = center_of_mass(model, data).template cast<double>();

  Matrix6<Scalar> J0 = Matrix6<Scalar>::Zero(), J0dot = Matrix6<Scalar>::Zero();
  Matrix6N<Scalar, N> Jm = Matrix6N<Scalar, N>::Zero(6, nq), Jmdot = Matrix6N<Scalar, N>::Zero(6, nq);
  jacobian(model, data, n, data.r[static_cast<std::size_t>(n)], J0, Jm);
  jacobian_derivative(model, data, n, data.r[static_cast<std::size_t>(n)], J0dot, Jmdot);
  m["J0"] = J0.template cast<double>();
  m["Jm"] = Jm.template cast<double>();
  m["J0dot"] = J0dot.template cast<double>();
  m["Jmdot"] = Jmdot.template cast<double>();
  NocMatrix<Scalar, N, NB> Nm(6 + 6 * n, 6 + nq), Nd(6 + 6 * n, 6 + nq);
  natural_orthogonal_complement(model, data, Nm);
  natural_orthogonal_complement_derivative(model, data, Nd);
  m["N"] = Nm.template cast<double>();
  m["Ndot"] = Nd.template cast<double>();
  return o;
}

/// Every dynamic quantity of one state in SPART's layout: M0_tilde, Mm_tilde (stack), H0, H0m,
/// Hm, C0, C0m, Cm0, Cm, tau0_ID, taum_ID (for u0dot, umdot), taum_FID, u0dot_FID (for umdot),
/// u0dot_FD, umdot_FD (for tau0, taum), plus H, C and u0dot/umdot of the Cholesky route
/// (u0dot_FDchol, umdot_FDchol), H^-1 by inverse_generalized_inertia (Hinv), the derivatives of
/// inverse dynamics (dtau_dq, dtau_du, dtau_dudot; at u0dot, umdot) and of forward dynamics
/// (dudot_dq, dudot_du, dudot_dtau; at tau0, taum), and the success flags (ok_FD, ok_FID,
/// ok_FDchol, ok_Hinv, ok_dudot as 1x1).
template <class Model>
Outputs evaluate_dynamics(const Model& model, const Inputs& s) {
  using Scalar = typename Model::Scalar;
  constexpr int N = Model::N, NB = Model::NB;
  KinematicsData<Scalar, N, NB> kin(model);
  DynamicsData<Scalar, N, NB> dyn(model);
  DenseDynamicsData<Scalar, N> dense(model);
  const int n = model.num_links(), nq = model.num_coordinates();
  const VectorN<Scalar, N> qm = s.qm.cast<Scalar>(), um = s.um.cast<Scalar>(), umdot = s.umdot.cast<Scalar>();
  const VectorN<Scalar, N> taum = s.taum.cast<Scalar>();
  const Vector6<Scalar> u0 = s.u0.cast<Scalar>(), u0dot = s.u0dot.cast<Scalar>();
  const Vector6<Scalar> wF0 = s.wF0.cast<Scalar>(), tau0 = s.tau0.cast<Scalar>();
  const Eigen::Matrix<Scalar, 6, NB> wFm = s.wFm.cast<Scalar>();
  update_kinematics(model, kin, s.R0.cast<Scalar>(), s.r0.cast<Scalar>(), qm, u0, um);

  Outputs o;
  auto& m = o.mat;
  auto put = [&m](const char* key, const auto& x) { m[key] = x.template cast<double>(); };
  // outputs start as NaN: every entry must be written
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  Matrix6<Scalar> H0 = Matrix6<Scalar>::Constant(nan), C0 = H0;
  Eigen::Matrix<Scalar, 6, N> H0m = Eigen::Matrix<Scalar, 6, N>::Constant(6, nq, nan), C0m = H0m;
  Eigen::Matrix<Scalar, N, 6> Cm0 = Eigen::Matrix<Scalar, N, 6>::Constant(nq, 6, nan);
  Eigen::Matrix<Scalar, N, N> Hm = Eigen::Matrix<Scalar, N, N>::Constant(nq, nq, nan), Cm = Hm;
  JointSpaceMatrix<Scalar, N> H = JointSpaceMatrix<Scalar, N>::Constant(6 + nq, 6 + nq, nan), C = H;
  generalized_inertia(model, kin, dyn, H0, H0m, Hm);
  composite_inertias(model, kin, dyn);
  put("M0_tilde", dyn.composite[0].matrix());
  for (int i = 1; i <= n; ++i)
    o.stacks["Mm_tilde"].push_back(dyn.composite[static_cast<std::size_t>(i)].matrix().template cast<double>());
  generalized_inertia(model, kin, dyn, H);
  convective_inertia(model, kin, dyn, C0, C0m, Cm0, Cm);
  convective_inertia(model, kin, dyn, C);
  put("H0", H0); put("H0m", H0m); put("Hm", Hm); put("H", H);
  put("C0", C0); put("C0m", C0m); put("Cm0", Cm0); put("Cm", Cm); put("C", C);

  Vector6<Scalar> tau0_id = Vector6<Scalar>::Constant(nan), u0dot_fid = tau0_id, u0dot_fd = tau0_id, u0dot_chol = tau0_id;
  VectorN<Scalar, N> taum_id = VectorN<Scalar, N>::Constant(nq, nan), taum_fid = taum_id, umdot_fd = taum_id,
                     umdot_chol = taum_id;
  inverse_dynamics(model, kin, dyn, u0dot, umdot, wF0, wFm, tau0_id, taum_id);
  put("tau0_ID", tau0_id); put("taum_ID", taum_id);
  const bool ok_fid = floating_inverse_dynamics(model, kin, dyn, umdot, wF0, wFm, u0dot_fid, taum_fid);
  put("u0dot_FID", u0dot_fid); put("taum_FID", taum_fid);
  const bool ok_fd = forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, u0dot_fd, umdot_fd);
  put("u0dot_FD", u0dot_fd); put("umdot_FD", umdot_fd);
  const bool ok_chol = forward_dynamics_cholesky(model, kin, dyn, dense, tau0, taum, wF0, wFm, u0dot_chol, umdot_chol);
  put("u0dot_FDchol", u0dot_chol); put("umdot_FDchol", umdot_chol);
  JointSpaceMatrix<Scalar, N> Hinv = JointSpaceMatrix<Scalar, N>::Constant(6 + nq, 6 + nq, nan);
  InverseInertiaData<Scalar, N, NB> inverse_work(model);
  const bool ok_hinv = inverse_generalized_inertia(model, kin, dyn, inverse_work, Hinv);
  put("Hinv", Hinv);
  m["ok_Hinv"] = Eigen::MatrixXd::Constant(1, 1, ok_hinv ? 1.0 : 0.0);
  // derivatives: inverse dynamics at (u0dot, umdot), forward dynamics at (tau0, taum)
  DerivativesData<Scalar, N, NB> derivatives_work(model);
  JointSpaceMatrix<Scalar, N> dq = Hinv, du = Hinv, dudot = Hinv;
  dq.setConstant(nan); du.setConstant(nan); dudot.setConstant(nan);
  inverse_dynamics_derivatives(model, kin, dyn, derivatives_work, u0dot, umdot, wF0, wFm, dq, du, dudot);
  put("dtau_dq", dq); put("dtau_du", du); put("dtau_dudot", dudot);
  dq.setConstant(nan); du.setConstant(nan); dudot.setConstant(nan);
  const bool ok_derivatives = forward_dynamics_derivatives(model, kin, dyn, derivatives_work, tau0, taum, wF0, wFm, dq, du, dudot);
  put("dudot_dq", dq); put("dudot_du", du); put("dudot_dtau", dudot);
  m["ok_dudot"] = Eigen::MatrixXd::Constant(1, 1, ok_derivatives ? 1.0 : 0.0);
  m["ok_FD"] = Eigen::MatrixXd::Constant(1, 1, ok_fd ? 1.0 : 0.0);
  m["ok_FID"] = Eigen::MatrixXd::Constant(1, 1, ok_fid ? 1.0 : 0.0);
  m["ok_FDchol"] = Eigen::MatrixXd::Constant(1, 1, ok_chol ? 1.0 : 0.0);
  return o;
}

// Compiled once, in evaluate.cpp, for the runtime-sized model every host tool loads: a file
// that calls them with a ModelXd links that copy instead of instantiating the whole library
// again (each instantiation costs a translation unit many seconds of compile time).
extern template Outputs evaluate_kinematics<ModelXd>(const ModelXd&, const Inputs&);
extern template Outputs evaluate_dynamics<ModelXd>(const ModelXd&, const Inputs&);

/// The inputs of a state from JSON in SPART's names: R0 (3 x 3, a list of rows), r0 (3), qm, um,
/// umdot, taum (n_q), u0, u0dot, wF0, tau0 (6), wFm (6 x n_links: 6 rows, one column per link).
/// Vectors may be flat lists or lists of one-element rows (a number for length 1); missing
/// inputs are zero (R0 the identity). An unknown key, a wrong size or a non-finite number is an
/// error naming the key. `Angles` (SPART's reference files) is accepted and ignored.
Loaded<Inputs> inputs_from_json(const nlohmann::json& j, const ModelXd& model);

/// Every output of a runtime-sized model: evaluate_kinematics and evaluate_dynamics merged.
Outputs evaluate(const ModelXd& model, const Inputs& inputs);

/// One plant step of the state (forces tau0, taum and wrenches wF0, wFm held over it; the
/// accelerations are not used) and its linearization (linearize_step), as JSON: "x_next", the
/// state after the step in the state file's layout (R0, r0, qm, u0, um), and "A", "B" as lists
/// of rows. `frames` says where tau0's force and the wrenches are fixed (inertial, or in their
/// bodies). `error` says what failed (forward dynamics at a stage), empty otherwise.
Loaded<nlohmann::json> linearize_to_json(const ModelXd& model, const Inputs& inputs, double h, StepIntegrator integrator,
                                         ForceFrames frames = {});

/// The SPART output keys `spart eval` reports, in order (those of the reference files).
const std::vector<std::string>& output_keys();

/// The outputs as JSON: matrices as lists of rows, 3-D arrays (RJ, RL, Im, Mm_tilde) as lists
/// of matrices. `keys` empty: every key of output_keys(); otherwise those (an unknown key is
/// an error naming it).
Loaded<nlohmann::json> outputs_to_json(const Outputs& outputs, const std::vector<std::string>& keys);

}  // namespace spart::io
