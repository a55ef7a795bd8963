// The Pinocchio side of `spart bench` (-DSPART_BENCH_PINOCCHIO=ON; docs/performance.md).
// Pinocchio's algorithms are instantiated here from its headers, with spart's compiler flags.
//
// The same system in both libraries: Pinocchio's root is a free-flyer whose frame is spart's
// base frame (at the base CoM); each moving body's joint frame is spart's moved joint frame,
// its placement in the parent's joint frame X_com(parent) * X_joint; a body on a fixed joint is
// lumped into its parent's joint (Pinocchio has no fixed joints in its kinematic tree).
// Coordinates: Pinocchio's free-flyer velocity is [v; w] of the base frame in the base frame,
// spart's u0 = [w in the base frame; r0dot in the inertial frame], so v = T u with
// T = [0 R0^T 0; 1 0 0; 0 0 1]: H = T^T M T, tau = T^T tau_pin, and the base acceleration
// a_pin = [R0^T r0ddot - w x v; wdot] (the derivative of the body-frame velocity).
#include "pinocchio_side.hpp"

#include "cases.hpp"

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <cmath>
#include <memory>
#include <sstream>

namespace spart::bench {

const char* pinocchio_counterpart(const std::string& algo) {
  if (algo == "kinematics") return "forwardKinematics(q)";
  if (algo == "velocities") return "forwardKinematics(q, v, a)";
  if (algo == "jacobian") return "computeJointJacobians + getJointJacobian";
  if (algo == "H") return "crba";
  if (algo == "C") return "computeCoriolisMatrix";
  if (algo == "id") return "rnea";
  if (algo == "fd") return "aba";
  if (algo == "inverse_inertia") return "computeMinverse";
  if (algo == "id_derivatives") return "computeRNEADerivatives";
  if (algo == "fd_derivatives") return "computeABADerivatives";
  return "";
}
bool pinocchio_available() { return true; }
std::string pinocchio_version() { return PINOCCHIO_VERSION; }

namespace {

namespace pin = pinocchio;

struct Converted {
  pin::Model model;
  std::vector<pin::JointIndex> joint;   // per spart body: the Pinocchio joint it moves with
  std::vector<pin::SE3> com;            // per spart body: its CoM frame in that joint's frame
  std::vector<int> v_index, q_index;    // per spart coordinate: its index in Pinocchio's v and q
  std::string error;
};

pin::JointModel revolute_or_prismatic(const Body<double>& b) {
  const Eigen::Vector3d& a = b.axis;
  const bool revolute = b.joint == JointType::revolute;
  for (int k = 0; k < 3; ++k)
    if (a(k) == 1.0 && a.norm() == 1.0) {  // Pinocchio's specialised joints for +x, +y, +z
      if (revolute) return k == 0 ? pin::JointModel(pin::JointModelRX()) : k == 1 ? pin::JointModel(pin::JointModelRY())
                                                                                  : pin::JointModel(pin::JointModelRZ());
      return k == 0 ? pin::JointModel(pin::JointModelPX()) : k == 1 ? pin::JointModel(pin::JointModelPY())
                                                                     : pin::JointModel(pin::JointModelPZ());
    }
  if (revolute) return pin::JointModelRevoluteUnaligned(a);
  return pin::JointModelPrismaticUnaligned(a);
}

Converted convert(const ModelXd& m) {
  Converted c;
  c.model.gravity.setZero();  // in orbit: no gravity, as in spart
  const int nb = m.num_bodies();
  c.joint.resize(static_cast<std::size_t>(nb));
  c.com.resize(static_cast<std::size_t>(nb));
  c.v_index.assign(static_cast<std::size_t>(m.num_coordinates()), -1);
  c.q_index = c.v_index;
  const auto inertia = [](const Body<double>& b) {
    return pin::Inertia(b.mass, Eigen::Vector3d::Zero(), b.inertia);  // about the CoM, CoM frame
  };
  c.joint[0] = c.model.addJoint(0, pin::JointModelFreeFlyer(), pin::SE3::Identity(), "base");
  c.com[0] = pin::SE3::Identity();
  c.model.appendBodyToJoint(c.joint[0], inertia(m.base()), c.com[0]);
  for (int i = 1; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<double>& b = m.body(i);
    const auto p = static_cast<std::size_t>(b.parent);
    const pin::SE3 joint_frame = c.com[p] * pin::SE3(b.R_joint, b.p_joint);  // in the parent's joint frame
    if (b.moves()) {
      c.joint[k] = c.model.addJoint(c.joint[p], revolute_or_prismatic(b), joint_frame, "body" + std::to_string(i));
      c.com[k] = pin::SE3(b.R_com, b.p_com);
      c.v_index[static_cast<std::size_t>(b.coordinate)] = c.model.joints[c.joint[k]].idx_v();
      c.q_index[static_cast<std::size_t>(b.coordinate)] = c.model.joints[c.joint[k]].idx_q();
    } else {
      c.joint[k] = c.joint[p];
      c.com[k] = joint_frame * pin::SE3(b.R_com, b.p_com);
    }
    c.model.appendBodyToJoint(c.joint[k], inertia(b), c.com[k]);
  }
  return c;
}

/// The state in Pinocchio's coordinates.
struct PinState {
  Eigen::VectorXd q, v, a, tau;
};

Eigen::MatrixXd velocity_map(const ModelXd& m, const Converted& c, const Eigen::Matrix3d& R0) {
  const int nu = 6 + m.num_coordinates();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nu, nu);  // v = T u
  T.block<3, 3>(0, 3) = R0.transpose();
  T.block<3, 3>(3, 0).setIdentity();
  for (int j = 0; j < m.num_coordinates(); ++j) T(c.v_index[static_cast<std::size_t>(j)], 6 + j) = 1.0;
  return T;
}

PinState pin_state(const ModelXd& m, const Converted& c, const State& s) {
  PinState p;
  p.q.setZero(c.model.nq);
  p.q.head<3>() = s.r0;
  p.q.segment<4>(3) = Eigen::Quaterniond(s.R0).coeffs();
  for (int j = 0; j < m.num_coordinates(); ++j) p.q(c.q_index[static_cast<std::size_t>(j)]) = s.qm(j);
  const Eigen::MatrixXd T = velocity_map(m, c, s.R0);
  const int nu = 6 + m.num_coordinates();
  Eigen::VectorXd u(nu), udot(nu), tau(nu);
  u << s.u0, s.um;
  udot << s.u0dot, s.umdot;
  tau << s.tau0, s.taum;
  p.v = T * u;
  p.a = T * udot;
  p.a.head<3>() -= p.v.segment<3>(3).cross(p.v.head<3>());  // a_lin = R0^T r0ddot - w x v
  p.tau = T * tau;  // tau = T^T tau_pin, and T is orthogonal
  return p;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

/// The derivatives through the change of coordinates of docs/dynamics.md ("Derivatives"):
/// T maps spart's u and configuration increment to Pinocchio's v and tangent, but T depends on
/// R0 and Pinocchio's base acceleration on v, so each derivative gains the blocks below.
template <class Report>
void check_derivatives(const ModelXd& m, const Converted& c, const State& s, const PinState& p, const Report& report) {
  const int nq = m.num_coordinates(), nu = 6 + nq;
  const Eigen::MatrixXd T = velocity_map(m, c, s.R0);
  const Eigen::Matrix3d& R0 = s.R0;
  const Eigen::Vector3d v_b = p.v.head<3>(), w_b = p.v.segment<3>(3);
  const auto upper_to_full = [](Eigen::MatrixXd X) {
    X.triangularView<Eigen::StrictlyLower>() = X.transpose();
    return X;
  };
  KinematicsData<double, Dynamic> kin(m);
  DynamicsData<double, Dynamic> dyn(m);
  DerivativesData<double, Dynamic> work(m);
  const Eigen::MatrixXd wFm = Eigen::MatrixXd::Zero(6, m.num_links());
  const Vector6<double> wF0 = Vector6<double>::Zero();
  pin::Data data(c.model);
  // inverse dynamics: dtau/ddelta = T^T (Dq T + Dv Vq + M Aq) + G, dtau/du = T^T (Dv T + M Au)
  Eigen::MatrixXd dq(nu, nu), du(nu, nu), dudot(nu, nu);
  update_kinematics(m, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  inverse_dynamics_derivatives(m, kin, dyn, work, s.u0dot, s.umdot, wF0, wFm, dq, du, dudot);
  pin::computeRNEADerivatives(c.model, data, p.q, p.v, p.a);
  const Eigen::MatrixXd M = upper_to_full(data.M);
  Eigen::MatrixXd Vq = Eigen::MatrixXd::Zero(nu, nu), Aq = Vq, Au = Vq, G = Vq;
  Vq.topLeftCorner<3, 3>() = skew(v_b);
  Aq.topLeftCorner<3, 3>() = skew(Eigen::Vector3d(R0.transpose() * s.u0dot.tail<3>())) - skew(w_b) * skew(v_b);
  Au.topLeftCorner<3, 3>() = skew(v_b);
  Au.block<3, 3>(0, 3) = -skew(w_b) * R0.transpose();
  G.block<3, 3>(3, 0) = -R0 * skew(Eigen::Vector3d(data.tau.head<3>()));
  report("dtau/dq", relative_difference(T.transpose() * (data.dtau_dq * T + data.dtau_dv * Vq + M * Aq) + G, dq));
  report("dtau/du", relative_difference(T.transpose() * (data.dtau_dv * T + M * Au), du));
  report("dtau/dudot", relative_difference(T.transpose() * M * T, dudot));
  // forward dynamics: udot = T^T (a_pin + [w_b x v_b; 0]) with a_pin = ABA(q, T u, T tau)
  update_kinematics(m, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  forward_dynamics_derivatives(m, kin, dyn, work, s.tau0, s.taum, wF0, wFm, dq, du, dudot);
  pin::computeABADerivatives(c.model, data, p.q, p.v, p.tau);
  const Eigen::MatrixXd Minv = upper_to_full(data.Minv);
  const Eigen::VectorXd y = T * work.udot;  // a_pin + [w_b x v_b; 0]
  Eigen::MatrixXd Tq = Eigen::MatrixXd::Zero(nu, nu), Cq = Tq, Cu = Tq, K = Tq;
  Tq.topLeftCorner<3, 3>() = skew(Eigen::Vector3d(p.tau.head<3>()));  // tau_pin = R0^T tau0's force
  Cq.topLeftCorner<3, 3>() = skew(w_b) * skew(v_b);
  Cu.topLeftCorner<3, 3>() = -skew(v_b);
  Cu.block<3, 3>(0, 3) = skew(w_b) * R0.transpose();
  K.block<3, 3>(3, 0) = -R0 * skew(Eigen::Vector3d(y.head<3>()));
  report("dudot/dq",
         relative_difference(T.transpose() * (data.ddq_dq * T + data.ddq_dv * Vq + Minv * Tq + Cq) + K, dq));
  report("dudot/du", relative_difference(T.transpose() * (data.ddq_dv * T + Cu), du));
  report("dudot/dtau", relative_difference(T.transpose() * Minv * T, dudot));
}

/// spart and Pinocchio on one state: the same poses, H, C u, inverse and forward dynamics, and
/// end-effector velocity. Bound: 1e-12 relative; a modelling mismatch gives differences of order 1
/// (the differences measured are in docs/performance.md).
void check_agreement(const ModelXd& m, const Converted& c, const State& s, const std::string& name,
                     std::vector<std::string>& errors) {
  constexpr double bound = 1e-12;
  const PinState p = pin_state(m, c, s);
  pin::Data data(c.model);
  const Eigen::MatrixXd T = velocity_map(m, c, s.R0);
  const int nq = m.num_coordinates(), nl = m.num_links();
  KinematicsData<double, Dynamic> kin(m);
  DynamicsData<double, Dynamic> dyn(m);
  const Eigen::MatrixXd wFm = Eigen::MatrixXd::Zero(6, nl);
  const Vector6<double> wF0 = Vector6<double>::Zero();
  std::ostringstream out;
  const auto report = [&](const char* what, double d) {
    if (!(d <= bound)) out << " " << what << " differs by " << d << ";";
  };
  // poses of every body's CoM frame
  update_kinematics(m, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  pin::forwardKinematics(c.model, data, p.q, p.v);
  double pose = 0;
  for (int i = 0; i < m.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const pin::SE3 X = data.oMi[c.joint[k]] * c.com[k];
    pose = std::max({pose, (X.translation() - kin.r[k]).norm(), (X.rotation() - kin.R[k]).norm()});
  }
  report("poses", pose);
  // H = T^T M T
  Eigen::MatrixXd H(6 + nq, 6 + nq);
  generalized_inertia(m, kin, dyn, H);
  pin::crba(c.model, data, p.q);
  Eigen::MatrixXd M = data.M;
  M.triangularView<Eigen::StrictlyLower>() = M.transpose();
  report("H", relative_difference(T.transpose() * M * T, H));
  // C u: spart's C u against Pinocchio's C v and the change of coordinates of the acceleration
  Eigen::MatrixXd C(6 + nq, 6 + nq);
  convective_inertia(m, kin, dyn, C);
  Eigen::VectorXd u(6 + nq);
  u << s.u0, s.um;
  pin::computeCoriolisMatrix(c.model, data, p.q, p.v);
  Eigen::VectorXd a_zero = Eigen::VectorXd::Zero(c.model.nv);  // u̇ = 0 in Pinocchio's coordinates
  a_zero.head<3>() = -p.v.segment<3>(3).cross(p.v.head<3>());
  report("C u", relative_difference(T.transpose() * (M * a_zero + data.C * p.v), C * u));
  // flying-base inverse dynamics
  Vector6<double> tau0;
  Eigen::VectorXd taum(nq);
  inverse_dynamics(m, kin, dyn, s.u0dot, s.umdot, wF0, wFm, tau0, taum);
  Eigen::VectorXd tau(6 + nq);
  tau << tau0, taum;
  pin::rnea(c.model, data, p.q, p.v, p.a);
  report("inverse dynamics", relative_difference(T.transpose() * data.tau, tau));
  // forward dynamics: the accelerations
  update_kinematics(m, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  Vector6<double> u0dot;
  Eigen::VectorXd umdot(nq);
  forward_dynamics(m, kin, dyn, s.tau0, s.taum, wF0, wFm, u0dot, umdot);
  pin::aba(c.model, data, p.q, p.v, p.tau);
  Eigen::VectorXd udot(6 + nq);
  udot << u0dot, umdot;
  Eigen::VectorXd a = T * udot;
  a.head<3>() -= p.v.segment<3>(3).cross(p.v.head<3>());
  report("forward dynamics", relative_difference(Eigen::VectorXd(data.ddq), a));
  // H^-1 = T^-1 M^-1 T^-T (Pinocchio fills the upper triangle of Minv)
  update_kinematics(m, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  Eigen::MatrixXd Hinv(6 + nq, 6 + nq);
  InverseInertiaData<double, Dynamic> inverse_work(m);
  inverse_generalized_inertia(m, kin, dyn, inverse_work, Hinv);
  pin::computeMinverse(c.model, data, p.q);
  Eigen::MatrixXd Minv = data.Minv;
  Minv.triangularView<Eigen::StrictlyLower>() = Minv.transpose();
  report("H^-1", relative_difference(T * Hinv * T.transpose(), Minv));
  check_derivatives(m, c, s, p, report);
  // end-effector (last body's CoM) velocity through each library's Jacobian
  const auto last = static_cast<std::size_t>(nl);
  Matrix6<double> J0;
  Eigen::MatrixXd Jm(6, nq);
  jacobian(m, kin, nl, kin.r[last], J0, Jm);
  const Vector6<double> twist = J0 * s.u0 + Jm * s.um;  // [w; velocity of the point]
  pin::computeJointJacobians(c.model, data, p.q);
  Eigen::MatrixXd J(6, c.model.nv);
  J.setZero();
  pin::getJointJacobian(c.model, data, c.joint[last], pin::LOCAL_WORLD_ALIGNED, J);
  const Vector6<double> vj = J * p.v;  // [velocity of the joint origin; w], world-aligned
  const pin::SE3 X = data.oMi[c.joint[last]] * c.com[last];
  Vector6<double> pin_twist;
  pin_twist << vj.tail<3>(), vj.head<3>() + vj.tail<3>().cross(X.translation() - data.oMi[c.joint[last]].translation());
  report("Jacobian", relative_difference(pin_twist, twist));
  if (!out.str().empty()) errors.push_back(name + ": spart and Pinocchio disagree:" + out.str());
}

template <class Scalar>
struct PinBench {
  pin::ModelTpl<Scalar> model;
  pin::DataTpl<Scalar> data;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> q, v, a, tau;
  typename pin::DataTpl<Scalar>::Matrix6x J;
  pin::JointIndex last;
  PinBench(const pin::Model& m, const PinState& s, pin::JointIndex tip)
      : model(m.cast<Scalar>()), data(model), q(s.q.cast<Scalar>()), v(s.v.cast<Scalar>()), a(s.a.cast<Scalar>()),
        tau(s.tau.cast<Scalar>()), J(6, model.nv), last(tip) {
    J.setZero();
  }
};

template <class Scalar>
void add_scalar(std::vector<Case>& cases, const CaseInfo& info, const Converted& c, const PinState& s,
                pin::JointIndex last) {
  using B = PinBench<Scalar>;
  auto w = std::make_shared<B>(c.model, s, last);
  const auto add = [&](const char* algo, auto call) {
    Case k;
    k.info = info;
    k.info.algo = algo;
    k.info.scalar = scalar_name<Scalar>();
    k.info.library = "pinocchio";
    k.body = [w, call](benchmark::State& state) {
      B& b = *w;
      for (auto _ : state) {
        benchmark::DoNotOptimize(b.q.data());
        benchmark::DoNotOptimize(b.v.data());
        call(b);
        benchmark::ClobberMemory();
      }
    };
    cases.push_back(std::move(k));
  };
  add("kinematics", [](B& b) {
    pin::forwardKinematics(b.model, b.data, b.q);
    benchmark::DoNotOptimize(b.data.oMi.back());
  });
  add("velocities", [](B& b) {
    pin::forwardKinematics(b.model, b.data, b.q, b.v, b.a);
    benchmark::DoNotOptimize(b.data.a.back());
  });
  add("jacobian", [](B& b) {
    pin::computeJointJacobians(b.model, b.data, b.q);
    pin::getJointJacobian(b.model, b.data, b.last, pin::LOCAL_WORLD_ALIGNED, b.J);
    benchmark::DoNotOptimize(b.J.data());
  });
  add("H", [](B& b) { benchmark::DoNotOptimize(pin::crba(b.model, b.data, b.q).data()); });
  add("C", [](B& b) { benchmark::DoNotOptimize(pin::computeCoriolisMatrix(b.model, b.data, b.q, b.v).data()); });
  add("id", [](B& b) { benchmark::DoNotOptimize(pin::rnea(b.model, b.data, b.q, b.v, b.a).data()); });
  add("fd", [](B& b) { benchmark::DoNotOptimize(pin::aba(b.model, b.data, b.q, b.v, b.tau).data()); });
  add("inverse_inertia", [](B& b) { benchmark::DoNotOptimize(pin::computeMinverse(b.model, b.data, b.q).data()); });
  add("id_derivatives", [](B& b) {
    pin::computeRNEADerivatives(b.model, b.data, b.q, b.v, b.a);
    benchmark::DoNotOptimize(b.data.dtau_dq.data());
  });
  add("fd_derivatives", [](B& b) {
    pin::computeABADerivatives(b.model, b.data, b.q, b.v, b.tau);
    benchmark::DoNotOptimize(b.data.ddq_dq.data());
  });
}

}  // namespace

void add_pinocchio_cases(std::vector<Case>& cases, const CaseInfo& info, const ModelXd& model, const State& state,
                         std::vector<std::string>& errors) {
  const Converted c = convert(model);
  check_agreement(model, c, state, info.model, errors);
  const PinState s = pin_state(model, c, state);
  CaseInfo i = info;
  i.path = "dynamic";  // Pinocchio's sizes are run-time sizes
  const pin::JointIndex last = c.joint.back();
  add_scalar<double>(cases, i, c, s, last);
  add_scalar<float>(cases, i, c, s, last);
}

}  // namespace spart::bench
