// spart/dynamics/inverse_inertia_data.hpp - the workspace of inverse_generalized_inertia (H^-1
// by the articulated-body recursion), also held by the derivatives' workspace.
#pragma once

#include "spart/model/model.hpp"

namespace spart {

/// Workspace of inverse_generalized_inertia: per body, one 6-row column per coordinate of H^-1
/// (the bias wrenches of every unit force on the way in, the accelerations on the way out),
/// 6 (6 + n) scalars a body. Built once (allocates only for a Dynamic model).
template <class Scalar, int N, int NB = N>
struct InverseInertiaData {
  static constexpr int NBodies = add_size(NB, 1);
  Array<Eigen::Matrix<Scalar, 6, add_size(N, 6)>, NBodies> columns{};

  /// Fixed sizes: ready to use. Dynamic: empty, construct from the model instead.
  InverseInertiaData() {
    if constexpr (NB != Dynamic) resize(NBodies, N);
  }
  /// Sized for the model (allocates only when the model is Dynamic).
  explicit InverseInertiaData(const Model<Scalar, N, NB>& model) { resize(model.num_bodies(), model.num_coordinates()); }

  void resize(int num_bodies, int num_coordinates) {
    detail::resize_if_dynamic<Eigen::Matrix<Scalar, 6, add_size(N, 6)>, NBodies>(columns, num_bodies);
    for (auto& c : columns) c.setZero(6, 6 + num_coordinates);
  }
};

}  // namespace spart
