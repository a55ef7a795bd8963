// spart._spart: the module, its exceptions and warning category, input checks and the
// workspace's result arrays.
#include "common.hpp"

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/ndarraytypes.h>  // the array struct's fields (no C-API table: nothing to import)

#include <cstdint>
#include <sstream>

namespace spart::python {

PyObject* model_warning = nullptr;

void warn_all(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(model_warning, w.c_str(), 1) != 0) throw nb::python_error();  // 1: the caller's line
}

std::string shape_text(const InArray& a) {
  std::ostringstream s;
  s << '(';
  for (std::size_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

void set_ndarray_type(nb::handle type);

namespace {
std::string expected_text(Eigen::Index rows, Eigen::Index cols) {
  return cols < 0 ? "(" + std::to_string(rows) + ",)" : "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")";
}
}  // namespace

nb::object real_array(nb::handle h, const char* name, bool copy) {
  // numpy's functions, looked up once and kept for the process (never released at exit, when the
  // interpreter may already be gone)
  static nb::handle asarray = nb::object(nb::module_::import_("numpy").attr("asarray")).release();
  static nb::handle require = nb::object(nb::module_::import_("numpy").attr("require")).release();
  static nb::handle array = nb::object(nb::module_::import_("numpy").attr("array")).release();
  nb::object a = asarray(h);
  const nb::object dtype = a.attr("dtype");
  const std::string kind = nb::cast<std::string>(dtype.attr("kind"));
  if (kind != "f" && kind != "i" && kind != "u" && kind != "b")
    throw nb::type_error((std::string(name) + ": expected real numbers, got an array of dtype " +
                          nb::cast<std::string>(dtype.attr("name")))
                             .c_str());
  // float64, native byte order, aligned, C order: a copy wherever the input is not (a strided
  // record field, an unaligned buffer, another dtype), and always when asked
  if (copy) return array(a, "dtype"_a = "float64", "order"_a = "C", "copy"_a = true);
  return require(a, "dtype"_a = "float64", "requirements"_a = nb::make_tuple("C", "A"));
}

namespace {
/// numpy.ndarray, looked up when the module loads.
PyTypeObject* ndarray_type = nullptr;

/// The float64 array behind h when it is one that can be read in place (native byte order,
/// aligned, strides whole elements), else nullptr. Reads numpy's array struct: no allocation.
PyArrayObject* readable_float64(nb::handle h) noexcept {
  if (!PyObject_TypeCheck(h.ptr(), ndarray_type)) return nullptr;
  auto* a = reinterpret_cast<PyArrayObject*>(h.ptr());
  if (PyArray_TYPE(a) != NPY_DOUBLE || PyArray_DESCR(a)->byteorder == NPY_OPPBYTE || !PyArray_ISALIGNED(a)) return nullptr;
  for (int i = 0; i < PyArray_NDIM(a); ++i)
    if (PyArray_STRIDES(a)[i] % npy_intp(sizeof(double)) != 0) return nullptr;
  return a;
}

std::string shape_of(const PyArrayObject* a) {
  std::ostringstream s;
  s << '(';
  for (int i = 0; i < PyArray_NDIM(a); ++i) s << (i ? ", " : "") << PyArray_DIMS(a)[i];
  s << (PyArray_NDIM(a) == 1 ? ",)" : ")");
  return s.str();
}
}  // namespace

void set_ndarray_type(nb::handle type) { ndarray_type = reinterpret_cast<PyTypeObject*>(type.ptr()); }

Input input(nb::handle h, const char* name, Eigen::Index rows, Eigen::Index cols) {
  Input in;
  if (h.is_none())
    throw nb::type_error((std::string(name) + ": expected an array of shape " + expected_text(rows, cols) + ", got None").c_str());
  PyArrayObject* a = readable_float64(h);
  if (!a) {  // converted once (lists, integers, float32, byte-swapped, unaligned or odd-strided arrays)
    in.converted = real_array(h, name, false);
    a = readable_float64(in.converted);
    if (!a) throw nb::type_error((std::string(name) + ": could not be read as float64").c_str());
  }
  const bool vector = cols < 0;
  const npy_intp* shape = PyArray_DIMS(a);
  const npy_intp* strides = PyArray_STRIDES(a);
  constexpr npy_intp size = sizeof(double);
  bool ok = false;
  if (PyArray_NDIM(a) == 1) {
    ok = vector && shape[0] == rows;
    in.row_stride = strides[0] / size;
    in.column_stride = rows * in.row_stride;
  } else if (PyArray_NDIM(a) == 2) {
    ok = shape[0] == rows && shape[1] == (vector ? 1 : cols);
    in.row_stride = strides[0] / size;
    in.column_stride = strides[1] / size;
  }
  if (!ok)
    throw nb::value_error((std::string(name) + ": expected shape " + expected_text(rows, cols) + ", got " + shape_of(a)).c_str());
  in.rows = rows;
  in.cols = vector ? 1 : cols;
  in.data = static_cast<const double*>(PyArray_DATA(a));
  return in;
}

namespace {
/// A read-only numpy array of the buffer, held alive by `owner` (the results' capsule).
nb::object view(const Eigen::MatrixXd& m, nb::handle owner) {
  return nb::cast(ResultArray(m.data(), {std::size_t(m.rows()), std::size_t(m.cols())}, owner,
                              {1, std::int64_t(m.rows())}));
}
nb::object view(const Eigen::VectorXd& v, nb::handle owner) {
  return nb::cast(ResultArray(v.data(), {std::size_t(v.size())}, owner, {1}));
}
}  // namespace

PyData::PyData(const PyModel& m)
    : num_bodies(m.model().num_bodies()), num_coordinates(m.model().num_coordinates()), kin(m.model()),
      dyn(m.model()), derivatives(m.model()), inverse(m.model()), linearization(m.model()), forces(m.model()),
      state(m.model().num_coordinates()), next_state(m.model().num_coordinates()),
      results(std::make_shared<Results>()) {
  const Eigen::Index n = num_coordinates, nu = 6 + n, nx = 12 + 2 * n;
  Results& r = *results;
  r.H.setZero(nu, nu); r.C.setZero(nu, nu); r.Hinv.setZero(nu, nu);
  r.N.setZero(6 * Eigen::Index(num_bodies), nu); r.Ndot.setZero(6 * Eigen::Index(num_bodies), nu);
  r.J0.setZero(6, 6); r.Jm.setZero(6, n); r.J0dot.setZero(6, 6); r.Jmdot.setZero(6, n);
  r.tau0.setZero(6); r.taum.setZero(n); r.u0dot.setZero(6); r.umdot.setZero(n);
  r.fid_u0dot.setZero(6); r.fid_taum.setZero(n);
  for (Eigen::MatrixXd* d : {&r.id_dq, &r.id_du, &r.id_dudot, &r.fd_dq, &r.fd_du, &r.fd_dtau}) d->setZero(nu, nu);
  r.x_next.setZero(state_size(num_coordinates));
  r.A.setZero(nx, nx);
  r.B.setZero(nx, nu);
  for (Eigen::VectorXd* v : {&r.com, &r.point, &r.linear_momentum, &r.angular_momentum}) v->setZero(3);
  r.in_base.setZero();
  r.in_wF0.setZero();
  r.in_joints.setZero(n);
  r.in_wFm.setZero(6, num_bodies - 1);
  // every array holds the capsule, the capsule the buffers
  nb::capsule owner(new std::shared_ptr<Results>(results),
                    [](void* p) noexcept { delete static_cast<std::shared_ptr<Results>*>(p); });
  H = view(r.H, owner); C = view(r.C, owner); Hinv = view(r.Hinv, owner);
  N = view(r.N, owner); Ndot = view(r.Ndot, owner);
  J0 = view(r.J0, owner); Jm = view(r.Jm, owner); J0dot = view(r.J0dot, owner); Jmdot = view(r.Jmdot, owner);
  tau0 = view(r.tau0, owner); taum = view(r.taum, owner); u0dot = view(r.u0dot, owner); umdot = view(r.umdot, owner);
  fid_u0dot = view(r.fid_u0dot, owner); fid_taum = view(r.fid_taum, owner);
  id_dq = view(r.id_dq, owner); id_du = view(r.id_du, owner); id_dudot = view(r.id_dudot, owner);
  fd_dq = view(r.fd_dq, owner); fd_du = view(r.fd_du, owner); fd_dtau = view(r.fd_dtau, owner);
  x_next = view(r.x_next, owner); A = view(r.A, owner); B = view(r.B, owner);
  com = view(r.com, owner); point = view(r.point, owner);
  linear_momentum = view(r.linear_momentum, owner); angular_momentum = view(r.angular_momentum, owner);
  id_out = nb::make_tuple(tau0, taum);
  fid_out = nb::make_tuple(fid_u0dot, fid_taum);
  fd_out = nb::make_tuple(u0dot, umdot);
  idd_out = nb::make_tuple(id_dq, id_du, id_dudot);
  fdd_out = nb::make_tuple(fd_dq, fd_du, fd_dtau);
  jacobian_out = nb::make_tuple(J0, Jm);
  jacobian_derivative_out = nb::make_tuple(J0dot, Jmdot);
  linearization_out = nb::make_tuple(x_next, A, B);
}

void check_sizes(const char* who, int bodies, int coordinates, const PyModel& m) {
  if (m.model().num_bodies() != bodies || m.model().num_coordinates() != coordinates)
    throw nb::value_error((std::string(who) + ": made for a model of " + std::to_string(bodies) + " bodies and " +
                           std::to_string(coordinates) + " coordinates, called with one of " +
                           std::to_string(m.model().num_bodies()) + " and " + std::to_string(m.model().num_coordinates()))
                              .c_str());
}

void PyData::check(const PyModel& m) const { check_sizes("data", num_bodies, num_coordinates, m); }

void PyData::require(unsigned needed, const char* who) const {
  const unsigned missing = needed & ~stages;
  if (missing == 0) return;
  std::string what;
  const auto add = [&](unsigned bit, const char* name) {
    if (missing & bit) what += (what.empty() ? "" : ", ") + std::string(name);
  };
  add(poses, "poses (forward_kinematics)");
  add(inertias, "inertias (link_inertias)");
  add(twists, "twists (velocities)");
  add(twist_rates, "twist rates (accelerations)");
  throw nb::value_error((std::string(who) + ": the workspace holds no " + what +
                         " for the current state: call spart.update_kinematics(model, data, R0, r0, qm, u0, um) first")
                            .c_str());
}

void check_state(const VectorMap& x, const char* name) {
  if (!unit_quaternion(x))
    throw nb::value_error((std::string(name) + ": the quaternion " + name + "[0:4] has norm " +
                           std::to_string(x.head<4>().norm()) + ", not 1 (a flat state holds a unit quaternion)")
                              .c_str());
}

void check_body(const PyModel& m, int body) {
  if (body < 0 || body >= m.model().num_bodies())
    throw nb::index_error(("body: " + std::to_string(body) + " is not a body of this model (0.." +
                           std::to_string(m.model().num_bodies() - 1) + ")")
                              .c_str());
}

}  // namespace spart::python

// The module's own heap use, counted (tests/python/test_no_allocation.py): on Linux the linker
// routes the module's calls of malloc and operator new here (-Wl,--wrap, src/python/CMakeLists.txt),
// the extension's C++ code and nanobind's alike; Python's and numpy's allocations are not counted.
#ifdef SPART_COUNT_HEAP_CALLS
#include <atomic>
#include <cstddef>
#include <new>
namespace {
std::atomic<unsigned long long> heap_calls{0};
}
extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
int __real_posix_memalign(void**, std::size_t, std::size_t);
void* __real__Znwm(std::size_t);
void* __real__Znam(std::size_t);
void* __real__ZnwmSt11align_val_t(std::size_t, std::align_val_t);
void* __wrap_malloc(std::size_t n) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t k, std::size_t n) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(k, n);
}
void* __wrap_realloc(void* p, std::size_t n) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, n);
}
int __wrap_posix_memalign(void** p, std::size_t a, std::size_t n) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real_posix_memalign(p, a, n);
}
void* __wrap__Znwm(std::size_t n) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real__Znwm(n);
}
void* __wrap__Znam(std::size_t n) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real__Znam(n);
}
void* __wrap__ZnwmSt11align_val_t(std::size_t n, std::align_val_t a) {
  heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __real__ZnwmSt11align_val_t(n, a);
}
}
#endif

NB_MODULE(_spart, m) {
  using namespace spart::python;
  m.doc() = "spart's C++ library (runtime-sized models, float64); use it through the `spart` package.";
  m.attr("__version__") = spart::version;
  set_ndarray_type(nb::module_::import_("numpy").attr("ndarray"));
#ifdef SPART_COUNT_HEAP_CALLS
  m.def("_heap_calls", [] { return heap_calls.load(std::memory_order_relaxed); },
        "Heap allocations the module's C++ code made so far (malloc and operator new; Linux builds).");
#endif
  static nb::exception<ModelError> model_error(m, "ModelError", PyExc_ValueError);
  static nb::exception<DynamicsError> dynamics_error(m, "DynamicsError", PyExc_ArithmeticError);
  model_error.attr("__doc__") = "A model that cannot be built (a ValueError): the message names the element (link, joint, "
                                "DH row, body) and, for malformed XML, the line.";
  dynamics_error.attr("__doc__") = "A call whose C++ counterpart returned false (an ArithmeticError): a non-finite "
                                   "input, or a joint whose subtree moves no inertia; its outputs are unreliable.";
  model_warning = PyErr_NewExceptionWithDoc("spart._spart.ModelWarning",
                                            "A model file loaded with something worth a look (a point mass, a "
                                            "semi-definite inertia, ...): the message names the element.",
                                            PyExc_UserWarning, nullptr);
  m.attr("ModelWarning") = nb::handle(model_warning);
  bind_model(m);
  bind_kinematics(m);
  bind_dynamics(m);
  bind_simulation(m);
  bind_batch(m);
  bind_compat(m);
  bind_control(m);
  bind_analysis(m);
}
