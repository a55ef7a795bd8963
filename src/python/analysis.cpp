// Analysis from Python (docs/analysis.md): the kinematic, static and dynamic manipulability
// ellipsoids of a point, the fixed-vehicle workspace (a joint-space grid swept, as points or as a
// planar occupancy grid) and the straight-path workspace. The sweeps and the paths run with the
// GIL released, on workspaces of their own (so that other Python threads may run meanwhile).
#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace spart::python {
namespace {

using Index = Eigen::Index;
/// A C-ordered buffer filled without the GIL, handed to numpy afterwards (which then owns it).
template <class T>
struct Buffer {
  explicit Buffer(std::size_t size) : data(new T[size == 0 ? 1 : size]()) {}
  std::unique_ptr<T[]> data;
  nb::ndarray<nb::numpy, T> array(std::initializer_list<std::size_t> shape) {
    T* p = data.get();
    nb::capsule owner(p, [](void* q) noexcept { delete[] static_cast<T*>(q); });
    data.release();
    return nb::ndarray<nb::numpy, T>(p, shape, owner);
  }
};

void refuse_if(bool bad, const char* message) {
  if (bad) throw nb::value_error(message);
}

bool is_selection(const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (Index i = 0; i < v.size(); ++i)
    if (!(v(i) == 0.0 || v(i) == 1.0)) return false;
  return true;
}

/// The base pose of a sweep: R0 (3x3, None: identity), r0 (3, None: zero).
struct BasePose {
  Matrix3<double> R = Matrix3<double>::Identity();
  Vector3<double> r = Vector3<double>::Zero();
  BasePose(ArrayLike R0, ArrayLike r0) {
    if (!R0.is_none()) R = input(R0, "R0", 3, 3).map();
    if (!r0.is_none()) r = input(r0, "r0", 3).vec();
  }
};

using ManipulabilityX = Manipulability<double, Dynamic, Dynamic>;
using GridX = JointSpaceGrid<double, Dynamic, Dynamic>;
using PathX = StraightPath<double, Dynamic, Dynamic>;

struct PyManipulability {
  PyManipulability(const PyModel& m, const ManipulabilityX::Options& o) : sizes(m), options(o), analysis(m.model(), o) {}
  Sizes sizes;
  ManipulabilityX::Options options;
  ManipulabilityX analysis;
};

struct PyGrid {
  PyGrid(const PyModel& m, int samples) : sizes(m), grid(m.model(), samples) {}
  Sizes sizes;
  GridX grid;
};

struct PyPath {
  PyPath(const PyModel& m, const PathX::Options& o) : sizes(m), path(m.model(), o) {}
  Sizes sizes;
  PathX path;
};

/// An ellipsoid as a dict: axes (m x m, columns), semi_axes (m), measure, dimension.
nb::dict ellipsoid(const Ellipsoid<double>& e) {
  nb::dict d;
  d["axes"] = copy_of(e.axes);
  d["semi_axes"] = copy_of(e.semi_axes);
  d["measure"] = e.measure;
  d["dimension"] = e.dimension;
  return d;
}

/// The poses (and inertias) the ellipsoids are computed from are finite. Checked before the call: for
/// a non-finite matrix Eigen's SVD reports InvalidInput and leaves zero singular values, which would
/// read as a singular pose (the header does not look at the SVD's info()).
void require_finite_state(const KinematicsX& kin, bool inertias, const char* what) {
  bool ok = true;
  for (std::size_t i = 0; ok && i < kin.R.size(); ++i)
    ok = kin.R[i].allFinite() && kin.r[i].allFinite() && kin.r_joint[i].allFinite() && kin.axis[i].allFinite() &&
         (!inertias || kin.inertia[i].allFinite());
  if (!ok)
    throw DynamicsError(std::string("Manipulability.") + what +
                        " failed: the data's poses or inertias are not finite (a non-finite state); no ellipsoid");
}

/// A finite result, or (allow_infinite: static semi-axes at a singular pose) one without NaN.
void require_result(const Ellipsoid<double>& e, bool allow_infinite, const char* what) {
  const bool ok = allow_infinite ? !(e.semi_axes.array().isNaN().any() || std::isnan(e.measure))
                                 : e.semi_axes.allFinite() && std::isfinite(e.measure);
  if (!ok)
    throw DynamicsError(std::string("Manipulability.") + what +
                        " failed: a non-finite result (an inertia that is not positive definite?)");
}

long long checked_size(const PyGrid& g, long long max_samples) {
  const long long k = g.grid.size();
  if (max_samples < 0 || k > max_samples)
    throw nb::value_error(("grid: " + (k == std::numeric_limits<long long>::max() ? std::string("more than 9e18") : std::to_string(k)) +
                           " samples, more than max_samples = " + std::to_string(max_samples) +
                           " (raise max_samples to sweep it)")
                              .c_str());
  return k;
}

/// One of the ellipsoids of a Manipulability, after the checks every one makes: the model's sizes,
/// the workspace's poses (`inertias`: and link inertias) for the state given (stale or none:
/// ValueError), a finite state and result (`infinite_ok`: infinite semi-axes allowed).
template <class Compute>
nb::dict ellipsoid_of(PyManipulability& s, const PyModel& model, PyData& w, const char* what, bool inertias,
                      bool infinite_ok, Compute&& compute) {
  s.sizes.check("Manipulability", model);
  w.check(model);
  w.require(PyData::poses | (inertias ? unsigned(PyData::inertias) : 0u), what);
  require_finite_state(w.kin, inertias, what);
  const Ellipsoid<double>& e = compute();
  require_result(e, infinite_ok, what);
  return ellipsoid(e);
}

}  // namespace

void bind_analysis(nb::module_& m) {
  // --- manipulability --------------------------------------------------------------------------
  nb::class_<PyManipulability>(
      m, "Manipulability",
      "Kinematic, static and dynamic manipulability ellipsoids of a point on the arm (docs/analysis.md, SPART paper "
      "Eq. 50-51). With J = S Jm (base held) or S J* (floating base, zero momentum) over the selected twist rows S, and "
      "M = Hm (base held) or H* = Hm - H0m^T H0^-1 H0m (floating): kinematic semi-axes sigma_i(J), measure "
      "km = sqrt(det(J J^T)); static semi-axes 1/sigma_i(J) along the same axes, measure 1/km; dynamic semi-axes "
      "sigma_i(J M^-1). Each method returns a dict: axes (m x m, principal directions as columns, in the order of the "
      "selected rows), semi_axes (m, descending), measure (float), dimension (m). Options are keyword arguments of "
      "the constructor; refused ones raise ValueError naming the option.")
      .def("__init__", [](PyManipulability* self, const PyModel& model, int body, ArrayLike point, ArrayLike rows,
                          bool floating_base) {
            ManipulabilityX::Options o;
            o.body = body;
            if (!point.is_none()) o.point = input(point, "point", 3).vec();
            if (!rows.is_none()) o.rows = input(rows, "rows", 6).vec();
            o.floating_base = floating_base;
            // the C++ class has no check(): these are what it needs
            refuse_if(body < 0 || body >= model.model().num_bodies(), "ManipulabilityOptions::body: not a body of the model");
            refuse_if(!o.point.allFinite(), "ManipulabilityOptions::point: must be finite");
            refuse_if(!is_selection(o.rows), "ManipulabilityOptions::rows: each entry must be 0 or 1");
            refuse_if(o.rows.sum() < 1, "ManipulabilityOptions::rows: select at least one row");
            new (self) PyManipulability(model, o);
          }, "model"_a, "body"_a = 0, "point"_a = nb::none(), "rows"_a = nb::none(), "floating_base"_a = false,
          "body, point (3, m, in the body's CoM frame; None: its CoM): the point; rows (6 of 0/1; None: (0, 0, 0, 1, "
          "1, 1), the linear velocity): the rows of the point's twist [omega; v] (inertial) the ellipsoid lives in, "
          "e.g. (0, 0, 0, 1, 1, 0) for planar x, y; floating_base: the base free with zero momentum (True) or held "
          "(False). Raises ValueError naming the option for a body the model does not have, a non-finite point, rows "
          "other than 0/1 or none selected.")
      .def_prop_ro("dimension", [](const PyManipulability& s) { return s.analysis.dimension(); },
                   "m, the number of selected rows.")
      .def("kinematic", [](PyManipulability& s, const PyModel& model, PyData& w) {
            return ellipsoid_of(s, model, w, "kinematic", s.options.floating_base, false, [&] { return s.analysis.kinematic(model.model(), w.kin, w.dyn); });
          }, "model"_a, "data"_a,
          "The kinematic ellipsoid t^T (J J^T)^-1 t = 1 of the twists of unit-norm joint rates: semi-axes in m/s (or "
          "rad/s) per unit joint rate, measure km = prod(semi_axes) (0 at a singular pose, and when there are more "
          "rows than joints). After spart.update_kinematics (poses and, floating, link inertias; rates unused). "
          "Raises spart.DynamicsError for a non-finite state (poses, inertias) or result.")
      .def("static_force", [](PyManipulability& s, const PyModel& model, PyData& w) {
            return ellipsoid_of(s, model, w, "static_force", s.options.floating_base, true, [&] { return s.analysis.static_force(model.model(), w.kin, w.dyn); });
          }, "model"_a, "data"_a,
          "The static ellipsoid F^T (J J^T) F = 1 of the forces balanced by unit-norm joint torques (tau = J^T F): "
          "semi-axes 1/sigma_i (largest first; inf along a direction lost at a singular pose), measure 1/km. After "
          "spart.update_kinematics. Raises spart.DynamicsError for a non-finite state or a NaN result (infinite "
          "semi-axes are returned).")
      .def("dynamic", [](PyManipulability& s, const PyModel& model, PyData& w) {
            return ellipsoid_of(s, model, w, "dynamic", true, false, [&] { return s.analysis.dynamic(model.model(), w.kin, w.dyn); });
          }, "model"_a, "data"_a,
          "The dynamic ellipsoid a^T (J M^-2 J^T)^-1 a = 1 of the point's accelerations from rest under unit-norm "
          "joint torques (a = J M^-1 tau; m/s^2 per N m): semi-axes sigma_i(J M^-1), measure their product. After "
          "spart.update_kinematics (poses and link inertias). Raises spart.DynamicsError for a non-finite state or "
          "result.")
      .def_prop_ro("options", [](const PyManipulability& s) {
            nb::dict d;
            d["body"] = s.options.body;
            d["point"] = copy_of(s.options.point);
            d["rows"] = copy_of(s.options.rows);
            d["floating_base"] = s.options.floating_base;
            return d;
          }, "The options as accepted (a new dict): body, point, rows, floating_base.");

  // --- fixed-vehicle workspace ---------------------------------------------------------------
  nb::class_<PyGrid>(m, "JointSpaceGrid",
                     "The joint-space grid of a workspace sweep: `samples` evenly spaced values per joint coordinate "
                     "from its lower to its upper limit, both included (a joint without limits sweeps [-pi, pi)). "
                     "Sample k is k written in base `samples`, joint 1 the fastest digit, so the order is fixed; "
                     "samples^n in all.")
      .def("__init__", [](PyGrid* self, const PyModel& model, int samples) {
            if (samples < 2)
              throw nb::value_error(("samples: expected 2 or more per joint, got " + std::to_string(samples)).c_str());
            new (self) PyGrid(model, samples);
          }, "model"_a, "samples"_a, "samples: values per joint coordinate (>= 2, else ValueError).")
      .def_prop_ro("size", [](const PyGrid& g) { return g.grid.size(); },
                   "samples^n, the number of samples (saturated at 2^63 - 1).")
      .def_prop_ro("samples_per_joint", [](const PyGrid& g) { return g.grid.samples_per_joint(); },
                   "The values per joint coordinate, as given.")
      .def("sample", [](const PyGrid& g, long long k) {
            if (k < 0 || k >= g.grid.size())
              throw nb::index_error(("k: " + std::to_string(k) + " is not a sample of the grid (0.." +
                                     std::to_string(g.grid.size() - 1) + ")")
                                        .c_str());
            Eigen::VectorXd q(g.sizes.num_coordinates);
            g.grid.sample(k, q);
            return copy_of(q);
          }, "k"_a, "The joint positions qm (n, rad or m; a new array) of sample k (0 <= k < size, else IndexError).");

  m.def("sweep_workspace", [](const PyModel& model, const PyGrid& g, int body, ArrayLike point, ArrayLike R0,
                              ArrayLike r0, bool return_joints, long long max_samples) {
          g.sizes.check("JointSpaceGrid", model);
          check_body(model, body);
          const Vector3<double> p = input(point, "point", 3).vec();
          const BasePose base(R0, r0);
          const long long count = checked_size(g, max_samples);
          const int n = g.sizes.num_coordinates;
          const std::size_t k = std::size_t(count);
          Buffer<double> points{3 * k}, joints{return_joints ? std::size_t(n) * k : 0};
          {
            KinematicsX kin(model.model());
            Eigen::VectorXd q(n);
            double* out = points.data.get();
            double* qs = joints.data.get();
            nb::gil_scoped_release release;
            sweep_workspace(model.model(), kin, g.grid, q, base.R, base.r, body, p,
                            [&](const Eigen::VectorXd& qk, const KinematicsX&, const Vector3<double>& x) {
                              Eigen::Map<Vector3<double>>{out} = x;
                              out += 3;
                              if (return_joints) {
                                Eigen::Map<Eigen::VectorXd>{qs, n} = qk;
                                qs += n;
                              }
                            });
          }
          auto pts = points.array({k, 3});
          if (!return_joints) return nb::object(nb::cast(pts));
          return nb::object(nb::make_tuple(pts, joints.array({k, std::size_t(n)})));
        }, "model"_a, "grid"_a, "body"_a, "point"_a, "R0"_a = nb::none(), "r0"_a = nb::none(),
        "return_joints"_a = false, "max_samples"_a = 10000000LL,
        "The fixed-vehicle workspace of a point (docs/analysis.md): with the base held at R0 (3x3, base -> inertial; "
        "None: identity) and r0 (3, m; None: zero), forward kinematics at every sample of grid (in its order), and the "
        "inertial position (m) of `point` (3, in body `body`'s CoM frame). Returns points (grid.size x 3), and with "
        "return_joints also the samples qm (grid.size x n): (points, qm); new arrays. The GIL is released during the "
        "sweep. Raises ValueError for a grid of more than max_samples samples (the points take 24 bytes each), "
        "IndexError for a body the model does not have.");

  m.def("workspace_occupancy", [](const PyModel& model, const PyGrid& g, int body, ArrayLike point, double x0,
                                  double y0, double cell, int nx, int ny, ArrayLike R0, ArrayLike r0,
                                  const PyManipulability* manipulability, long long max_samples) {
          g.sizes.check("JointSpaceGrid", model);
          check_body(model, body);
          const Vector3<double> p = input(point, "point", 3).vec();
          const BasePose base(R0, r0);
          if (!(cell > 0) || !std::isfinite(cell))
            throw nb::value_error(("cell: expected a positive cell size, got " + std::to_string(cell)).c_str());
          if (!std::isfinite(x0) || !std::isfinite(y0)) throw nb::value_error("x0, y0: expected finite numbers");
          if (nx < 1 || ny < 1 || double(nx) * double(ny) > 1e9)
            throw nb::value_error(("nx, ny: expected 1 or more cells each, at most 1e9 in all, got " + std::to_string(nx) +
                                   " x " + std::to_string(ny))
                                      .c_str());
          if (manipulability) manipulability->sizes.check("manipulability", model);
          checked_size(g, max_samples);
          const std::size_t cells = std::size_t(nx) * std::size_t(ny);
          Buffer<bool> occupied{cells}, boundary{cells};
          Buffer<double> km{manipulability ? cells : 0}, xs{std::size_t(nx)}, ys{std::size_t(ny)};
          long long visited = 0, inside = 0;
          {
            OccupancyGrid<double> grid(x0, y0, cell, nx, ny);
            KinematicsX kin(model.model());
            DynamicsX dyn(model.model());
            std::unique_ptr<ManipulabilityX> measure;
            if (manipulability) measure = std::make_unique<ManipulabilityX>(manipulability->analysis);  // this call's own
            Eigen::VectorXd q(g.sizes.num_coordinates);
            double* best = km.data.get();
            nb::gil_scoped_release release;
            visited = sweep_workspace(model.model(), kin, g.grid, q, base.R, base.r, body, p,
                                      [&](const Eigen::VectorXd&, const KinematicsX&, const Vector3<double>& x) {
                                        int i = 0, j = 0;
                                        if (!grid.cell_of(x.x(), x.y(), i, j)) return;
                                        grid.mark(x.x(), x.y());
                                        ++inside;
                                        if (!measure) return;
                                        link_inertias(model.model(), kin);  // H0 for a floating-base km
                                        const double v = measure->kinematic(model.model(), kin, dyn).measure;
                                        double& b = best[std::size_t(j) * std::size_t(nx) + std::size_t(i)];
                                        b = std::max(b, v);
                                      });
            for (int j = 0; j < ny; ++j)
              for (int i = 0; i < nx; ++i) {
                const std::size_t c = std::size_t(j) * std::size_t(nx) + std::size_t(i);
                occupied.data[c] = grid.occupied(i, j);
                boundary.data[c] = grid.boundary(i, j);
              }
            for (int i = 0; i < nx; ++i) xs.data[std::size_t(i)] = grid.x(i);
            for (int j = 0; j < ny; ++j) ys.data[std::size_t(j)] = grid.y(j);
          }
          nb::dict d;
          const std::size_t rows = std::size_t(ny), cols = std::size_t(nx);
          d["occupied"] = occupied.array({rows, cols});
          d["boundary"] = boundary.array({rows, cols});
          if (manipulability) d["km"] = km.array({rows, cols});
          d["x"] = xs.array({cols});
          d["y"] = ys.array({rows});
          d["samples"] = visited;
          d["inside"] = inside;
          return d;
        }, "model"_a, "grid"_a, "body"_a, "point"_a, "x0"_a, "y0"_a, "cell"_a, "nx"_a, "ny"_a, "R0"_a = nb::none(),
        "r0"_a = nb::none(), "manipulability"_a = nb::none(), "max_samples"_a = 100000000LL,
        "The fixed-vehicle workspace as a planar occupancy grid (docs/analysis.md, SPART paper Fig. 5): the sweep of "
        "sweep_workspace, each point marking the cell of the inertial x-y plane it falls in (z ignored), cells of "
        "side `cell` (m) over [x0, x0 + nx cell) x [y0, y0 + ny cell). Returns a dict of new arrays indexed [j, i] "
        "(row j: y, column i: x): occupied (ny x nx, bool), boundary (ny x nx, bool: occupied with an empty or "
        "outside 4-neighbour, the outer and inner outlines), x (nx) and y (ny) the cell centres, samples (swept) and "
        "inside (the samples that fell in the grid); with a Manipulability (built for this model) also km (ny x nx): "
        "the largest kinematic measure of the samples in each cell (0 where none). The GIL is released during the "
        "sweep. Raises ValueError for a cell that is not > 0, no cells, or a grid of more than max_samples samples.");

  // --- straight-path workspace ---------------------------------------------------------------
  nb::enum_<PathStop>(m, "PathStop", "Why a straight path ended (StraightPath.run).")
      .value("distance", PathStop::distance, "The whole max_distance was travelled.")
      .value("joint_limit", PathStop::joint_limit, "A joint reached its position limit (the result's joint says which).")
      .value("singularity", PathStop::singularity,
             "The line needs joint rates above max_joint_rate: the Jacobian of the followed rows is (near) singular.")
      .value("off_path", PathStop::off_path, "The point left the line by more than path_tolerance.")
      .value("failed", PathStop::failed, "A non-finite state, or a base inertia that is not positive definite.");

  nb::class_<PyPath>(m, "StraightPath",
                     "The straight-path workspace (docs/analysis.md, SPART paper Fig. 6): from a starting "
                     "configuration at rest, a point of the arm moves along a straight line, the base free with zero "
                     "momentum (or held), until a joint limit, a singularity or leaving the line stops it. Resolved "
                     "motion rate (exact) gives the joint rates per unit path length, the configuration is integrated "
                     "in the path length by RK4, and the stop is located by bisection. Options are keyword arguments "
                     "of the constructor; refused ones raise ValueError naming the option.")
      .def("__init__", [](PyPath* self, const PyModel& model, int body, ArrayLike point, bool floating_base,
                          ArrayLike rows, double step, double max_distance, double max_joint_rate, double path_tolerance,
                          double feedback, int refinements) {
            PathX::Options o;
            o.body = body;
            if (!point.is_none()) o.point = input(point, "point", 3).vec();
            o.floating_base = floating_base;
            if (!rows.is_none()) o.rows = input(rows, "rows", 3).vec();
            o.step = step;
            o.max_distance = max_distance;
            o.max_joint_rate = max_joint_rate;
            o.path_tolerance = path_tolerance;
            o.feedback = feedback;
            o.refinements = refinements;
            // the C++ class has no check(): these are what it needs
            refuse_if(body < 0 || body >= model.model().num_bodies(), "StraightPathOptions::body: not a body of the model");
            refuse_if(!o.point.allFinite(), "StraightPathOptions::point: must be finite");
            refuse_if(!is_selection(o.rows), "StraightPathOptions::rows: each entry must be 0 or 1");
            refuse_if(o.rows.sum() < 1, "StraightPathOptions::rows: follow at least one row");
            refuse_if(!(step > 0) || !std::isfinite(step), "StraightPathOptions::step: must be finite and > 0");
            refuse_if(!(max_distance >= 0) || !std::isfinite(max_distance),
                      "StraightPathOptions::max_distance: must be finite and >= 0");
            refuse_if(!(max_joint_rate > 0), "StraightPathOptions::max_joint_rate: must be > 0");
            refuse_if(!(path_tolerance > 0), "StraightPathOptions::path_tolerance: must be > 0");
            refuse_if(!(feedback >= 0) || !std::isfinite(feedback), "StraightPathOptions::feedback: must be finite and >= 0");
            refuse_if(refinements < 0, "StraightPathOptions::refinements: must be >= 0");
            new (self) PyPath(model, o);
          }, "model"_a, "body"_a = 0, "point"_a = nb::none(), "floating_base"_a = true, "rows"_a = nb::none(),
          "step"_a = 1e-3, "max_distance"_a = 10.0, "max_joint_rate"_a = 100.0, "path_tolerance"_a = 1e-4,
          "feedback"_a = 100.0, "refinements"_a = 30,
          "body, point (3, m, in the body's CoM frame; None: its CoM): the moving point; floating_base: the base floats "
          "with zero momentum (True) or is held (False); rows (3 of 0/1; None: all three): the inertial x, y, z rows of "
          "the point's velocity that follow the line, e.g. (1, 1, 0) for a planar arm; step (m): the path length of "
          "one RK4 step; max_distance (m); max_joint_rate (rad or m per m of path): above it the path stops at a "
          "singularity; path_tolerance (m): the largest distance from the line; feedback (1/m): of the distance to "
          "the line's current point; refinements: bisections that locate the stop (to step * 2^-refinements). Raises "
          "ValueError naming the option for a value the algorithm cannot use.")
      .def("run", [](const PyPath& self, const PyModel& model, ArrayLike R0, ArrayLike r0, ArrayLike qm,
                     ArrayLike direction, bool record) {
            self.sizes.check("StraightPath", model);
            const int n = self.sizes.num_coordinates;
            const BasePose base(R0, r0);
            const Input q = input(qm, "qm", n);
            const Vector3<double> d = input(direction, "direction", 3).vec();
            const Vector3<double> masked = self.path.options().rows.asDiagonal() * d;
            if (!(masked.norm() > 0) || !masked.allFinite())
              throw nb::value_error("direction: expected a finite direction with a nonzero component in the followed rows");
            StateX start(n), end(n);
            start.base_attitude = Eigen::Quaterniond(base.R);
            start.base_position = base.r;
            start.joint_positions = q.vec();
            std::vector<double> s_rec, points_rec, states_rec;
            const Index nx = state_size(n);
            StraightPathResult<double> r;
            {
              PathX path = self.path;  // this call's own, as the workspaces: other threads may run meanwhile
              KinematicsX kin(model.model());
              DynamicsX dyn(model.model());
              Eigen::VectorXd x(nx);
              if (record) {
                const double expected = std::min(1e6, path.options().max_distance / path.options().step + 2);
                s_rec.reserve(std::size_t(expected));
              }
              nb::gil_scoped_release release;
              if (record)
                r = path.run(model.model(), kin, dyn, start, d, end,
                             [&](double s, const StateX& state, const Vector3<double>& p, const KinematicsX&) {
                               s_rec.push_back(s);
                               points_rec.insert(points_rec.end(), p.data(), p.data() + 3);
                               state_to_vector(state, n, x);
                               states_rec.insert(states_rec.end(), x.data(), x.data() + nx);
                             });
              else
                r = path.run(model.model(), kin, dyn, start, d, end);
            }
            nb::dict out;
            out["stop"] = r.stop;
            out["start"] = copy_of(r.start);
            out["end"] = copy_of(r.end);
            out["distance"] = r.distance;
            out["max_deviation"] = r.max_deviation;
            out["joint"] = r.joint;
            out["steps"] = r.steps;
            out["R0"] = copy_of(end.base_rotation());
            out["r0"] = copy_of(end.base_position);
            out["qm"] = copy_of(end.joint_positions);
            if (record) {
              const std::size_t count = s_rec.size();
              Buffer<double> s{count}, pts{3 * count}, xs{std::size_t(nx) * count};
              std::copy(s_rec.begin(), s_rec.end(), s.data.get());
              std::copy(points_rec.begin(), points_rec.end(), pts.data.get());
              std::copy(states_rec.begin(), states_rec.end(), xs.data.get());
              out["s"] = s.array({count});
              out["points"] = pts.array({count, 3});
              out["states"] = xs.array({count, std::size_t(nx)});
            }
            return out;
          }, "model"_a, "R0"_a, "r0"_a, "qm"_a, "direction"_a, "record"_a = false,
          "One path from the configuration R0 (3x3, base -> inertial), r0 (3, m), qm (n), at rest, along `direction` "
          "(3, inertial; its followed rows normalized here). Returns a dict: stop (spart.PathStop), start and end "
          "(3, the point's inertial positions, m), distance (travelled along the line, m), max_deviation (largest "
          "distance from the line, m), joint (the coordinate at its limit for joint_limit, else -1), steps (accepted "
          "RK4 steps), and the end configuration R0 (3x3), r0 (3), qm (n); with record=True also s (K), points (K x 3) "
          "and states (K x (13 + 2 n), flat states with zero velocities) of the start and every accepted step. A "
          "start outside the joint limits stops at once (joint_limit, distance 0); a failure is reported as "
          "stop == PathStop.failed, not raised. Raises ValueError for a direction with no finite, nonzero component "
          "in the followed rows. The GIL is released during the path (on workspaces of the call's own).")
      .def_prop_ro("options", [](const PyPath& s) {
            const PathX::Options& o = s.path.options();
            nb::dict d;
            d["body"] = o.body;
            d["point"] = copy_of(o.point);
            d["floating_base"] = o.floating_base;
            d["rows"] = copy_of(o.rows);
            d["step"] = o.step;
            d["max_distance"] = o.max_distance;
            d["max_joint_rate"] = o.max_joint_rate;
            d["path_tolerance"] = o.path_tolerance;
            d["feedback"] = o.feedback;
            d["refinements"] = o.refinements;
            return d;
          }, "The options as accepted (a new dict).");
}

}  // namespace spart::python
