// spart/model/dh.hpp - serial arms from a Denavit-Hartenberg table (SPART paper Table 1,
// SPART's DH_Serial2robot).
#pragma once

#include "spart/error.hpp"
#include "spart/model/model.hpp"
#include "spart/model/validate.hpp"
#include "spart/spatial.hpp"

#include <cmath>

namespace spart {

/// One row of the table: the joint J_i and the link L_i it carries.
/// d, theta, a, alpha relate J_i to the next joint J_{i+1} (Table 1): distance d and
/// rotation theta along/about k_i, then distance a and rotation alpha along/about the
/// common normal i_{i+1}. theta (revolute) or d (prismatic) is offset by the joint variable.
template <class Scalar>
struct DhRow {
  JointType type = JointType::revolute;
  Scalar d = 0, theta = 0, a = 0, alpha = 0;
  /// From the link's centre of mass to the origin of J_{i+1} (for the last link: to the
  /// end-effector frame), in the link frame (whose axes are those of J_{i+1}). SPART: man(i).b.
  Vector3<Scalar> com_to_next = Vector3<Scalar>::Zero();
  Scalar mass = 0;
  Matrix3<Scalar> inertia = Matrix3<Scalar>::Zero();  ///< about the CoM, link frame
  JointLimits<Scalar> limits{};
};

/// A serial arm on a base. SPART's DH_data: man(i) = rows[i], base.T_L0_J1 = base_to_first_joint,
/// EE.theta / EE.d = end_effector_theta / end_effector_d.
template <class Scalar, int NB>
struct DhTable {
  Array<DhRow<Scalar>, NB> rows{};
  Pose<Scalar> base_to_first_joint{};  ///< J_1 in the base CoM frame
  Scalar base_mass = 0;
  Matrix3<Scalar> base_inertia = Matrix3<Scalar>::Zero();
  Scalar end_effector_theta = 0;  ///< final rotation about k of the last transform
  Scalar end_effector_d = 0;      ///< final translation along k of the last transform
};

/// The DH transform of one row at joint variable 0: J_{i+1} in J_i.
template <class Scalar>
Pose<Scalar> dh_transform(const DhRow<Scalar>& row) noexcept {
  using std::cos;
  using std::sin;
  const Scalar ct = cos(row.theta), st = sin(row.theta), ca = cos(row.alpha), sa = sin(row.alpha);
  Pose<Scalar> t;
  t.R << ct, -st * ca, st * sa,
         st, ct * ca, -ct * sa,
         Scalar(0), sa, ca;
  t.p << row.a * ct, row.a * st, row.d;
  return t;
}

/// A model built from a DH table and the end-effector frame in the last link's CoM frame.
template <class Scalar, int N, int NB>
struct DhModel {
  Model<Scalar, N, NB> model{};
  Pose<Scalar> end_effector{};  ///< SPART's T_Ln_EE
};

/// Build the model (SPART's DH_Serial2robot). Joint i has parent i-1 and axis k (z);
/// link i's CoM frame has the axes of J_{i+1} (of the end-effector frame for the last link).
/// N (moving joints) defaults to the number of rows; fixed rows carry no coordinate.
/// For NB = Dynamic, pass a table whose rows are sized. The error is validate()'s with its
/// default options (point masses accepted, as the loaders accept them); pass the model to
/// validate(model, ValidationOptions{true}) for the strict mass-property check.
template <int N = 0, class Scalar, int NB>
Result<DhModel<Scalar, (N == 0 ? NB : N), NB>> model_from_dh(const DhTable<Scalar, NB>& table) {
  constexpr int NQ = (N == 0 ? NB : N);
  Result<DhModel<Scalar, NQ, NB>> out;
  const int n = static_cast<int>(table.rows.size());
  int nq = 0;
  for (const auto& r : table.rows) nq += r.type == JointType::fixed ? 0 : 1;
  if (n < 1 || (NQ != Dynamic && nq != NQ)) {
    out.error = {ErrorCode::bad_size, -1, Field::none};
    return out;
  }
  Model<Scalar, NQ, NB>& m = out.value.model;
  if constexpr (NB == Dynamic) m = Model<Scalar, NQ, NB>(n, nq);
  m.edit_body(0).mass = table.base_mass;
  m.edit_body(0).inertia = table.base_inertia;
  int q = 0;
  for (int i = 1; i <= n; ++i) {
    const DhRow<Scalar>& row = table.rows[static_cast<std::size_t>(i - 1)];
    Body<Scalar>& b = m.edit_body(i);
    b.parent = i - 1;
    b.joint = row.type;
    b.coordinate = row.type == JointType::fixed ? -1 : q++;
    b.axis = Vector3<Scalar>::UnitZ();
    const Pose<Scalar> joint_in_parent =
        i == 1 ? table.base_to_first_joint
               : Pose<Scalar>{Matrix3<Scalar>::Identity(), table.rows[static_cast<std::size_t>(i - 2)].com_to_next};
    b.R_joint = joint_in_parent.R;
    b.p_joint = joint_in_parent.p;
    Pose<Scalar> next = dh_transform(row);
    if (i == n) {
      using std::cos;
      using std::sin;
      Pose<Scalar> ee;
      const Scalar c = cos(table.end_effector_theta), s = sin(table.end_effector_theta);
      ee.R << c, -s, Scalar(0), s, c, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
      ee.p << Scalar(0), Scalar(0), table.end_effector_d;
      next = next * ee;
    }
    const Pose<Scalar> com = next * Pose<Scalar>{Matrix3<Scalar>::Identity(), -row.com_to_next};
    b.R_com = com.R;
    b.p_com = com.p;
    b.mass = row.mass;
    b.inertia = row.inertia;
    b.limits = row.limits;
  }
  out.value.end_effector = {Matrix3<Scalar>::Identity(), table.rows[static_cast<std::size_t>(n - 1)].com_to_next};
  m.record_shapes();
  out.error = validate(m);
  return out;
}

}  // namespace spart
