// The loaders' policy on mass properties (docs/urdf.md, "Mass properties"): one text for the
// URDF and the SPART robot-struct loaders, so that both refuse and warn in the same words.
#include "spart/io/mass_properties.hpp"

#include "spart/dynamics/composite_inertia.hpp"
#include "spart/kinematics/forward_kinematics.hpp"
#include "spart/model/validate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace spart::io {
namespace {

/// What the default accepts with a warning and the strict check refuses.
bool strict_only(ErrorCode c) {
  return c == ErrorCode::inertia_point_mass || c == ErrorCode::inertia_not_positive_definite ||
         c == ErrorCode::inertia_triangle_inequality || c == ErrorCode::inertia_without_mass;
}

/// The joint-space inertia each moving joint moves, H_ii = p_i^T M~_i p_i (Eq. 44's diagonal:
/// the composite inertia of the joint's subtree seen along its twist vector), at joint
/// positions q, into h (one entry per body); h[0]: the largest diagonal entry of H's base block.
/// O(bodies), on workspaces the caller sized once.
void moved_inertias(const ModelXd& model, const Eigen::VectorXd& q, KinematicsData<double, Dynamic>& kin,
                    DynamicsData<double, Dynamic>& dyn, std::vector<double>& h) {
  forward_kinematics(model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q);
  link_inertias(model, kin);
  composite_inertias(model, kin, dyn);
  h.assign(static_cast<std::size_t>(model.num_bodies()), 0.0);
  h[0] = std::max(dyn.composite[0].mass, dyn.composite[0].rotational.diagonal().maxCoeff());  // R0 = 1
  for (int i = 1; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (model.body(i).moves()) h[k] = dyn.motion[k].dot(dyn.composite[k].apply(dyn.motion[k]));
  }
}

/// A moving joint whose column of H is zero: its subtree has mass (validate() checks that) but
/// all of it lies on the joint's axis, as point masses or rods along it. H_ii is a sum of
/// non-negative terms, so it is zero only when every one is; it is evaluated at q = 0 and at
/// joint positions no URDF is drawn at, and the joint is refused when it is zero at both. Zero
/// means below epsilon times H's largest diagonal entry: H's condition number would exceed
/// 1/epsilon, singular in double precision. -1 when every joint moves inertia.
int joint_moving_no_inertia(const ModelXd& model) {
  const int nq = model.num_coordinates();
  if (nq == 0) return -1;
  Eigen::VectorXd generic(nq);
  for (int c = 0; c < nq; ++c) generic(c) = 0.4 + 0.3 * std::sqrt(c + 2.0);  // irrational, off multiples of pi/2
  KinematicsData<double, Dynamic> kin(model);
  DynamicsData<double, Dynamic> dyn(model);
  std::vector<double> at_zero, at_generic;
  moved_inertias(model, Eigen::VectorXd::Zero(nq), kin, dyn, at_zero);
  moved_inertias(model, generic, kin, dyn, at_generic);
  double largest = 0;  // H's largest diagonal entry
  for (std::size_t k = 0; k < at_zero.size(); ++k) largest = std::max({largest, at_zero[k], at_generic[k]});
  const double zero = std::numeric_limits<double>::epsilon() * largest;
  for (int i = 1; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (model.body(i).moves() && at_zero[k] <= zero && at_generic[k] <= zero) return i;
  }
  return -1;
}

}  // namespace

MassPropertyReport check_model(const NamedModel& named, bool strict_mass_properties) {
  MassPropertyReport out;
  const ModelXd& model = named.model;
  if (std::string big = check_magnitudes(named); !big.empty()) {
    out.error = std::move(big);
    return out;
  }
  if (const Error e = validate(model, ValidationOptions{strict_mass_properties})) {
    out.error = format_error(e, named);
    if (strict_mass_properties && strict_only(e.code))
      out.error += " (refused by the strict mass-property check; by default it loads with a warning)";
    return out;
  }
  if (const int i = joint_moving_no_inertia(model); i > 0) {
    out.error = format_error({ErrorCode::joint_moves_no_inertia, i, Field::joint}, named);
    return out;
  }
  if (!strict_mass_properties)  // a warning for each body the strict check would refuse
    for (int i = 0; i < model.num_bodies(); ++i)
      if (const Error e = validate_mass_properties(model.body(i), i, ValidationOptions{true})) {
        out.warnings.push_back(format_error(e, named) +
                               (e.code == ErrorCode::inertia_without_mass ? ": kept, as SPART keeps it"
                                                                          : ": loaded as given") +
                               " (the strict mass-property check refuses it)");
      }
  return out;
}

}  // namespace spart::io
