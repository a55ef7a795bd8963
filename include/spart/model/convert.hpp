// spart/model/convert.hpp - a model with other compile-time sizes (e.g. a loaded
// runtime-sized model as a fixed-size one for a controller).
#pragma once

#include "spart/error.hpp"
#include "spart/model/model.hpp"

namespace spart {

/// Copy `m` into a Model<Scalar, N2, NB2>; bad_size when the counts do not fit.
template <int N2, int NB2, class Scalar, int N, int NB>
Result<Model<Scalar, N2, NB2>> resize_model(const Model<Scalar, N, NB>& m) {
  Result<Model<Scalar, N2, NB2>> out;
  if ((NB2 != Dynamic && m.num_links() != NB2) || (N2 != Dynamic && m.num_coordinates() != N2)) {
    out.error = {ErrorCode::bad_size, -1, Field::none};
    return out;
  }
  out.value = m.template make_like<Scalar, N2, NB2>();
  for (int i = 0; i < m.num_bodies(); ++i) out.value.set_body(i, m.body(i));
  return out;
}

}  // namespace spart
