// The Python extension's shared pieces: the bound model and workspace, reading numpy inputs
// (any layout, checked shapes) and the workspace's result arrays.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>  // every translation unit: one caster of std::string

#include "spart/io/robot_json.hpp"
#include "spart/spart.hpp"

#include <Eigen/Core>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace spart::python {

namespace nb = nanobind;
using namespace nanobind::literals;

using KinematicsX = KinematicsData<double, Dynamic, Dynamic>;
using DynamicsX = DynamicsData<double, Dynamic, Dynamic>;
using DerivativesX = DerivativesData<double, Dynamic, Dynamic>;
using InverseInertiaX = InverseInertiaData<double, Dynamic, Dynamic>;
using LinearizationX = StepLinearizationData<double, Dynamic, Dynamic>;
using StateX = FloatingBaseState<double, Dynamic>;
using ForcesX = GeneralizedForces<double, Dynamic, Dynamic>;
using PlantX = FloatingBasePlant<double, Dynamic, Dynamic>;

/// spart.Model: a runtime-sized model with its names (and, for a DH arm, its end-effector).
struct PyModel {
  io::NamedModel named;
  Pose<double> end_effector{};  ///< on the last body (identity unless the model says)
  const ModelXd& model() const noexcept { return named.model; }
};

/// Errors the package raises: spart.ModelError (a ValueError) for a model that cannot be built,
/// spart.DynamicsError (an ArithmeticError) for a call whose C++ counterpart returned false.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct DynamicsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// spart.ModelWarning, the category of the loaders' warnings (set by the module).
extern PyObject* model_warning;
/// Issue each loader warning through Python's warnings (an error when the filter says so).
void warn_all(const std::vector<std::string>& warnings);

// --- inputs -------------------------------------------------------------------------------
/// An array argument as it arrives (anything numpy.asarray takes; read by input()). Its own
/// type so that signatures and stubs say numpy.typing.ArrayLike.
struct ArrayLike {
  nb::handle h;
  bool is_none() const { return h.is_none(); }
  operator nb::handle() const { return h; }
};

using InArray = nb::ndarray<const double, nb::device::cpu>;
using MatrixMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using VectorMap = Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<Eigen::Dynamic>>;

/// An input argument while a call reads it: where its values are. A float64 numpy array of
/// native byte order is read in place, whatever its strides (no copy, no allocation); anything
/// else that holds real numbers (lists, integers, float32) is converted once, into `converted`.
struct Input {
  nb::object converted;
  const double* data = nullptr;
  Eigen::Index rows = 0, cols = 0, row_stride = 1, column_stride = 1;
  MatrixMap map() const { return MatrixMap(data, rows, cols, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(column_stride, row_stride)); }
  /// The values of a vector argument (rows x 1).
  VectorMap vec() const { return VectorMap(data, rows, Eigen::InnerStride<Eigen::Dynamic>(row_stride)); }
};
/// The argument `name` as a rows x cols matrix, or a ValueError "name: expected shape (r, c),
/// got (a, b)". A vector (cols = -1) is (rows,) or (rows, 1).
Input input(nb::handle h, const char* name, Eigen::Index rows, Eigen::Index cols = -1);
/// h as an aligned, C-ordered float64 numpy array of native byte order (itself when it is one;
/// `copy`: always a copy, for inputs read while the GIL is released), or a TypeError naming the
/// argument when it does not hold real numbers (complex, object, text).
nb::object real_array(nb::handle h, const char* name, bool copy);
/// "(a, b)" of an array's shape.
std::string shape_text(const InArray& a);

// --- results ------------------------------------------------------------------------------
/// A result buffer and the read-only numpy array that views it; the buffers outlive the arrays
/// (they are held by a capsule every array references), so an array kept by the caller stays
/// valid after its workspace is gone; the next call of the same function overwrites it.
struct Results;
using ResultArray = nb::ndarray<nb::numpy, const double>;

/// A new C-ordered float64 array holding a copy of m (1-D for a column-vector type), owned by numpy.
using OutArray = nb::ndarray<nb::numpy, double>;
using RowMajorX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class D>
OutArray copy_of(const Eigen::MatrixBase<D>& m) {
  auto* copy = new RowMajorX(m);
  nb::capsule owner(copy, [](void* p) noexcept { delete static_cast<RowMajorX*>(p); });
  const std::size_t rows = std::size_t(copy->rows()), cols = std::size_t(copy->cols());
  if constexpr (D::ColsAtCompileTime == 1) return OutArray(copy->data(), {rows}, owner);
  else return OutArray(copy->data(), {rows, cols}, owner);
}
/// A new zeroed C-ordered array of the given shape, owned by numpy (filled by the caller).
template <class T>
nb::ndarray<nb::numpy, T> new_array(std::initializer_list<std::size_t> shape) {
  std::size_t size = 1;
  for (std::size_t s : shape) size *= s;
  T* v = new T[size == 0 ? 1 : size]();
  nb::capsule owner(v, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  return nb::ndarray<nb::numpy, T>(v, shape, owner);
}

/// An IndexError unless `body` is a body of the model.
void check_body(const PyModel& m, int body);
/// A ValueError "who: made for a model of B bodies and C coordinates, called with one of ..."
/// unless the model has those sizes.
void check_sizes(const char* who, int num_bodies, int num_coordinates, const PyModel& m);

/// What a call returns (the workspace's arrays, typed so that the stubs name them).
using Array = nb::typed<nb::object, ResultArray>;
using Pair = nb::typed<nb::tuple, ResultArray, ResultArray>;
using Triple = nb::typed<nb::tuple, ResultArray, ResultArray, ResultArray>;
template <class T>
T returned(const nb::object& o) {
  return nb::borrow<T>(o);
}

/// spart.Data: the workspace of every algorithm for one model's sizes, and its results.
struct PyData {
  explicit PyData(const PyModel& m);

  int num_bodies, num_coordinates;
  KinematicsX kin;
  DynamicsX dyn;
  DerivativesX derivatives;
  InverseInertiaX inverse;
  LinearizationX linearization;
  ForcesX forces;                      ///< the loads of a linearize_step call
  StateX state, next_state;            ///< a state to linearize at, and the step's end
  std::shared_ptr<Results> results;
  // The results' arrays (each a view of a buffer in `results`).
  nb::object H, C, Hinv, N, Ndot, J0, Jm, J0dot, Jmdot, tau0, taum, u0dot, umdot, fid_u0dot, fid_taum, id_dq, id_du,
      id_dudot, fd_dq, fd_du, fd_dtau, x_next, A, B;
  nb::object com, point, linear_momentum, angular_momentum;
  // The tuples the calls return (made once: the same arrays every call).
  nb::object id_out, fid_out, fd_out, idd_out, fdd_out, jacobian_out, jacobian_derivative_out, linearization_out;

  /// Refuses a model of other sizes than the workspace's.
  void check(const PyModel& m) const;

  /// What the workspace's kinematics hold for the state last given: the calls that need a stage
  /// refuse a workspace without it ("call spart.update_kinematics first"), rather than compute
  /// from zeros or a stale state. forward_kinematics sets poses alone (a new pose makes the
  /// inertias and twists stale), update_kinematics all three.
  enum Stage : unsigned { poses = 1, inertias = 2, twists = 4, twist_rates = 8, kinematic_state = poses | inertias | twists };
  unsigned stages = 0;
  void require(unsigned needed, const char* who) const;
};

/// The model sizes an object was made for (a controller, a grid); its calls refuse others.
struct Sizes {
  explicit Sizes(const PyModel& m) : num_bodies(m.model().num_bodies()), num_coordinates(m.model().num_coordinates()) {}
  int num_bodies, num_coordinates;
  void check(const char* who, const PyModel& m) const { check_sizes(who, num_bodies, num_coordinates, m); }
  void check(const char* who, const PyModel& m, const PyData& w) const {
    check(who, m);
    w.check(m);
    w.require(PyData::kinematic_state, who);
  }
};

struct Results {
  Eigen::MatrixXd H, C, Hinv, N, Ndot, J0, Jm, J0dot, Jmdot;
  Eigen::VectorXd tau0, taum, u0dot, umdot, fid_u0dot, fid_taum;
  Eigen::MatrixXd id_dq, id_du, id_dudot, fd_dq, fd_du, fd_dtau;
  Eigen::VectorXd x_next;
  Eigen::MatrixXd A, B;
  Eigen::VectorXd com, point, linear_momentum, angular_momentum;
  // The inputs of a dynamics call, copied (src/python/dynamics.cpp, loads())
  Vector6<double> in_base, in_wF0;
  Eigen::VectorXd in_joints;
  Eigen::Matrix<double, 6, Eigen::Dynamic> in_wFm;
};

/// The flat state of the Python API: [quaternion w, x, y, z (base -> inertial); r0; qm; u0; um],
/// 13 + 2 n numbers.
inline Eigen::Index state_size(int n) { return 13 + 2 * Eigen::Index(n); }
/// False when the quaternion x[0:4] of a flat state is finite but not of unit norm (to 1e-6: a
/// zero or a scaled quaternion is a malformed state, not an attitude).
template <class X>
bool unit_quaternion(const X& x) {
  const double norm = std::sqrt(x(0) * x(0) + x(1) * x(1) + x(2) * x(2) + x(3) * x(3));
  return !std::isfinite(norm) || std::abs(norm - 1.0) <= 1e-6;
}
/// One plant step by the integrator asked for (FloatingBasePlant::step or
/// step_semi_implicit_euler); false as they return it.
inline bool step(PlantX& plant, const ModelXd& model, StateX& s, double h, const ForcesX& forces,
                 StepIntegrator integrator) noexcept {
  return integrator == StepIntegrator::rk4 ? plant.step(model, s, h, forces)
                                           : plant.step_semi_implicit_euler(model, s, h, forces);
}
/// A ValueError for a flat state whose quaternion is not a unit one.
void check_state(const VectorMap& x, const char* name);
template <class X>
void state_from_vector(const X& x, int n, StateX& s) {
  s.base_attitude = Eigen::Quaterniond(x(0), x(1), x(2), x(3));
  s.base_position = x.template segment<3>(4);
  s.joint_positions = x.segment(7, n);
  s.base_velocity = x.template segment<6>(7 + n);
  s.joint_rates = x.segment(13 + n, n);
}
template <class X>
void state_to_vector(const StateX& s, int n, X&& x) {
  x(0) = s.base_attitude.w();
  x(1) = s.base_attitude.x();
  x(2) = s.base_attitude.y();
  x(3) = s.base_attitude.z();
  x.template segment<3>(4) = s.base_position;
  x.segment(7, n) = s.joint_positions;
  x.template segment<6>(7 + n) = s.base_velocity;
  x.segment(13 + n, n) = s.joint_rates;
}

}  // namespace spart::python

namespace nanobind::detail {
template <>
struct type_caster<spart::python::ArrayLike> {
  NB_TYPE_CASTER(spart::python::ArrayLike, const_name("numpy.typing.ArrayLike"))
  bool from_python(handle src, uint8_t, cleanup_list*) noexcept {
    value.h = src;
    return true;
  }
  static handle from_cpp(const spart::python::ArrayLike& a, rv_policy, cleanup_list*) noexcept { return a.h.inc_ref(); }
};
}  // namespace nanobind::detail

namespace spart::python {

// Module parts (one translation unit each).
void bind_model(nb::module_& m);
void bind_data_views(nb::class_<PyData>& data);  ///< the kinematic quantities of spart.Data
void bind_kinematics(nb::module_& m);
void bind_dynamics(nb::module_& m);
void bind_simulation(nb::module_& m);
void bind_batch(nb::module_& m);
void bind_compat(nb::module_& m);
void bind_control(nb::module_& m);
void bind_analysis(nb::module_& m);

}  // namespace spart::python
