// spart.Model: loading (URDF, SPART robot JSON, DH tables, the NPS arm), reading the tree, and
// pickling; spart.Data, the workspace.
#include "common.hpp"

#include "spart/io/load.hpp"
#include "spart/io/mass_properties.hpp"

#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <limits>

namespace spart::python {
namespace {

PyModel loaded(io::Loaded<io::NamedModel>&& l) {
  if (!l.ok()) throw ModelError(l.error);
  warn_all(l.warnings);
  PyModel out;
  out.named = std::move(l.value);
  return out;
}

const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    default: return "fixed";
  }
}
JointType joint_type_of(const std::string& s, const std::string& where) {
  if (s == "revolute") return JointType::revolute;
  if (s == "prismatic") return JointType::prismatic;
  if (s == "fixed") return JointType::fixed;
  throw ModelError(where + ": joint type '" + s + "' is not 'revolute', 'prismatic' or 'fixed'");
}

/// A checked model of bodies given from Python (a DH table, a pickle): the loaders' checks and
/// warnings (io::check_model).
PyModel checked(io::NamedModel&& named, bool strict, bool warn = true) {
  named.model.record_shapes();
  const io::MassPropertyReport report = io::check_model(named, strict);
  if (!report.error.empty()) throw ModelError(report.error);
  if (warn) warn_all(report.warnings);
  PyModel out;
  out.named = std::move(named);
  return out;
}

template <class M>
nb::object owned(const M& value, std::initializer_list<std::size_t> shape) {
  // a copy the array owns (the model's numbers are never written through it)
  auto* copy = new Eigen::Matrix<double, Eigen::Dynamic, 1>(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 1>>(
      value.data(), Eigen::Index(value.size())));
  nb::capsule owner(copy, [](void* p) noexcept { delete static_cast<Eigen::Matrix<double, Eigen::Dynamic, 1>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, double>(copy->data(), shape, owner));
}

/// Per body (or per coordinate) values as one array: (count, ...) in C order.
template <class F>
nb::object stacked(int count, int width, std::initializer_list<std::size_t> shape, F&& value_of) {
  Eigen::Matrix<double, Eigen::Dynamic, 1> v(Eigen::Index(count) * width);
  for (int i = 0; i < count; ++i) value_of(i, v.data() + Eigen::Index(i) * width);
  return owned(v, shape);
}

void put_matrix3(const Matrix3<double>& m, double* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m(r, c);  // C order: row by row
}
Matrix3<double> matrix3_of(nb::handle h, const char* name) {
  return input(h, name, 3, 3).map();
}
Vector3<double> vector3_of(nb::handle h, const char* name) {
  return input(h, name, 3).vec();
}

nb::dict body_dict(const PyModel& m, int i) {
  const Body<double>& b = m.model().body(i);
  nb::dict d;
  d["name"] = m.named.body_names[std::size_t(i)];
  d["joint_name"] = m.named.joint_names[std::size_t(i)];
  d["parent"] = b.parent;
  d["joint"] = joint_type_name(b.joint);
  d["coordinate"] = b.coordinate;
  auto mat = [](const Matrix3<double>& x) {
    Eigen::Matrix<double, 9, 1> v;
    put_matrix3(x, v.data());
    return owned(v, {3, 3});
  };
  auto vec = [](const Vector3<double>& x) { return owned(x, {3}); };
  d["axis"] = vec(b.axis);
  d["R_joint"] = mat(b.R_joint);
  d["p_joint"] = vec(b.p_joint);
  d["R_com"] = mat(b.R_com);
  d["p_com"] = vec(b.p_com);
  d["mass"] = b.mass;
  d["inertia"] = mat(b.inertia);
  d["lower"] = b.limits.lower;
  d["upper"] = b.limits.upper;
  d["velocity"] = b.limits.velocity;
  d["effort"] = b.limits.effort;
  return d;
}

/// d[key] as T, or a ModelError naming the body and the key.
template <class T>
T field(nb::dict d, const char* key, const std::string& where) {
  if (!d.contains(key)) throw ModelError(where + ": no '" + key + "'");
  T value;
  if (!nb::try_cast(d[key], value)) throw ModelError(where + ": '" + key + "' is not a " + (std::is_same_v<T, std::string> ? "string" : std::is_same_v<T, int> ? "whole number" : "number"));
  return value;
}
template <class V>
V array_field(nb::dict d, const char* key, const std::string& where) {
  if (!d.contains(key)) throw ModelError(where + ": no '" + key + "'");
  const std::string name = where + ": " + key;
  if constexpr (V::ColsAtCompileTime == 1) return input(d[key], name.c_str(), V::RowsAtCompileTime).vec();
  else return input(d[key], name.c_str(), 3, 3).map();
}

/// The inverse of body_dict (pickles, and models built from Python).
Body<double> body_from_dict(nb::dict d, int i) {
  const std::string where = "body " + std::to_string(i);
  static const char* known[] = {"name", "joint_name", "parent", "joint", "coordinate", "axis", "R_joint", "p_joint",
                                "R_com", "p_com", "mass", "inertia", "lower", "upper", "velocity", "effort"};
  for (auto item : d) {
    std::string key;
    if (!nb::try_cast(item.first, key) ||
        std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) == std::end(known))
      throw ModelError(where + ": unknown key '" + nb::cast<std::string>(nb::str(item.first)) + "'");
  }
  Body<double> b;
  b.parent = field<int>(d, "parent", where);
  b.joint = joint_type_of(field<std::string>(d, "joint", where), where);
  b.coordinate = field<int>(d, "coordinate", where);
  b.axis = array_field<Vector3<double>>(d, "axis", where);
  b.R_joint = array_field<Matrix3<double>>(d, "R_joint", where);
  b.p_joint = array_field<Vector3<double>>(d, "p_joint", where);
  b.R_com = array_field<Matrix3<double>>(d, "R_com", where);
  b.p_com = array_field<Vector3<double>>(d, "p_com", where);
  b.mass = field<double>(d, "mass", where);
  b.inertia = array_field<Matrix3<double>>(d, "inertia", where);
  b.limits = {field<double>(d, "lower", where), field<double>(d, "upper", where), field<double>(d, "velocity", where),
              field<double>(d, "effort", where)};
  return b;
}

PyModel from_bodies(const std::string& name, nb::list bodies, bool strict, bool warn = true) {
  const int nb_ = int(nb::len(bodies));
  if (nb_ < 1) throw ModelError("a model has at least its base (body 0)");
  int nq = 0;
  for (int i = 0; i < nb_; ++i) {
    nb::dict d;
    if (!nb::try_cast(bodies[std::size_t(i)], d)) throw ModelError("body " + std::to_string(i) + ": not a dict");
    if (field<std::string>(d, "joint", "body " + std::to_string(i)) != "fixed") ++nq;
  }
  io::NamedModel named;
  named.name = name;
  named.model = ModelXd(nb_ - 1, nq);
  for (int i = 0; i < nb_; ++i) {
    nb::dict d;
    nb::try_cast(bodies[std::size_t(i)], d);  // a dict: checked above
    const std::string where = "body " + std::to_string(i);
    named.body_names.push_back(d.contains("name") ? field<std::string>(d, "name", where) : "body_" + std::to_string(i));
    named.joint_names.push_back(d.contains("joint_name") ? field<std::string>(d, "joint_name", where) : std::string());
    named.model.edit_body(i) = body_from_dict(d, i);
  }
  return checked(std::move(named), strict, warn);
}

nb::tuple model_state(const PyModel& m) {
  nb::list bodies;
  for (int i = 0; i < m.model().num_bodies(); ++i) bodies.append(body_dict(m, i));
  Eigen::Matrix<double, 12, 1> ee;
  ee << m.end_effector.R.reshaped(), m.end_effector.p;
  return nb::make_tuple(m.named.name, bodies, owned(ee, {12}));
}

PyModel nps_arm_model() {
  const DhModel<double, 4, 4> arm = nps_arm<double>();
  io::NamedModel named;
  named.name = "nps_fss_arm";
  named.model = resize_model<Dynamic, Dynamic>(arm.model).value;
  named.body_names = {"base", "link_1", "link_2", "link_3", "link_4"};
  named.joint_names = {"", "joint_1", "joint_2", "joint_3", "joint_4"};
  PyModel out = checked(std::move(named), false);
  out.end_effector = arm.end_effector;
  return out;
}

PyModel dh_model(nb::list rows, double base_mass, ArrayLike base_inertia, ArrayLike base_to_first_joint_R,
                 ArrayLike base_to_first_joint_p, double end_effector_theta, double end_effector_d, bool strict) {
  DhTable<double, Dynamic> table;
  table.base_mass = base_mass;
  table.base_inertia = matrix3_of(base_inertia, "base_inertia");
  if (!base_to_first_joint_R.is_none()) table.base_to_first_joint.R = matrix3_of(base_to_first_joint_R, "base_to_first_joint_R");
  if (!base_to_first_joint_p.is_none()) table.base_to_first_joint.p = vector3_of(base_to_first_joint_p, "base_to_first_joint_p");
  table.end_effector_theta = end_effector_theta;
  table.end_effector_d = end_effector_d;
  if (nb::len(rows) < 1) throw ModelError("a DH table has at least one row");
  for (std::size_t i = 0; i < nb::len(rows); ++i) {
    const std::string where = "DH row " + std::to_string(i + 1);
    nb::dict d;
    if (!nb::try_cast(rows[i], d)) throw ModelError(where + ": not a dict");
    static const char* known[] = {"type", "d", "theta", "a", "alpha", "com_to_next", "mass", "inertia",
                                  "lower", "upper", "velocity", "effort"};
    for (auto item : d) {
      std::string key;
      nb::try_cast(item.first, key);
      if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) == std::end(known))
        throw ModelError(where + ": unknown key '" + key + "'");
    }
    auto number = [&](const char* key, double fallback) { return d.contains(key) ? field<double>(d, key, where) : fallback; };
    DhRow<double> row;
    row.type = d.contains("type") ? joint_type_of(field<std::string>(d, "type", where), where) : JointType::revolute;
    row.d = number("d", 0);
    row.theta = number("theta", 0);
    row.a = number("a", 0);
    row.alpha = number("alpha", 0);
    if (d.contains("com_to_next")) row.com_to_next = vector3_of(d["com_to_next"], "com_to_next");
    row.mass = number("mass", 0);
    if (d.contains("inertia")) row.inertia = matrix3_of(d["inertia"], "inertia");
    const double inf = std::numeric_limits<double>::infinity();
    row.limits = {number("lower", -inf), number("upper", inf), number("velocity", inf), number("effort", inf)};
    table.rows.push_back(row);
  }
  const auto built = model_from_dh(table);
  io::NamedModel named;
  named.name = "dh_arm";
  named.model = built.value.model;
  named.body_names.push_back("base");
  named.joint_names.push_back("");
  for (std::size_t i = 1; i <= table.rows.size(); ++i) {
    named.body_names.push_back("link_" + std::to_string(i));
    named.joint_names.push_back("joint_" + std::to_string(i));
  }
  if (!built.ok()) throw ModelError(io::format_error(built.error, named));
  PyModel out = checked(std::move(named), strict);
  out.end_effector = built.value.end_effector;
  return out;
}

}  // namespace

void bind_model(nb::module_& m) {
  nb::class_<PyModel>(m, "Model",
                      "A spacecraft-manipulator system: body 0 is the base, bodies 1..num_links the links, every parent "
                      "numbered before its child; num_coordinates of the joints move (one coordinate each, qm in body "
                      "order). Units SI (m, kg, rad). Build it with a from_* method or spart.nps_arm(); it pickles.")
      .def_static("from_urdf", [](const std::filesystem::path& path, bool strict_inertia) {
            io::UrdfOptions o;
            o.strict_mass_properties = strict_inertia;
            return loaded(io::model_from_urdf_file(path.string(), o));
          }, "path"_a, "strict_inertia"_a = false,
          "Load a URDF file (the root link is the base; bodies numbered depth-first as SPART's urdf2robot). Each "
          "accepted oddity (a point mass, a semi-definite inertia) gives a spart.ModelWarning naming the link; "
          "strict_inertia=True refuses them. Raises spart.ModelError (a ValueError) naming the element.")
      .def_static("from_urdf_string", [](const std::string& xml, bool strict_inertia) {
            io::UrdfOptions o;
            o.strict_mass_properties = strict_inertia;
            return loaded(io::model_from_urdf_string(xml, o));
          }, "xml"_a, "strict_inertia"_a = false, "As from_urdf, from the document's text.")
      .def_static("from_json", [](const std::filesystem::path& path, bool strict_inertia) {
            return loaded(io::robot_from_json_file(path.string(), io::RobotJsonOptions{strict_inertia}));
          }, "path"_a, "strict_inertia"_a = false,
          "Load a SPART robot struct stored as JSON (the `robot` of SPART's reference files, or a file with a "
          "`robot` member). Warnings and errors as from_urdf.")
      .def_static("from_json_string", [](const std::string& text, bool strict_inertia) {
            return loaded(io::robot_from_json_text(text, io::RobotJsonOptions{strict_inertia}));
          }, "text"_a, "strict_inertia"_a = false, "As from_json, from the JSON text.")
      .def_static("from_dh", &dh_model, "rows"_a, "base_mass"_a, "base_inertia"_a,
                  "base_to_first_joint_R"_a = nb::none(),
                  "base_to_first_joint_p"_a = nb::none(), "end_effector_theta"_a = 0.0, "end_effector_d"_a = 0.0,
                  "strict_inertia"_a = false,
                  "A serial arm from a Denavit-Hartenberg table (SPART's DH_Serial2robot, paper Table 1). rows: one "
                  "dict per joint with 'type' ('revolute', 'prismatic' or 'fixed'), 'd', 'theta', 'a', 'alpha' (m, "
                  "rad), 'com_to_next' (3, the link's CoM to the next joint, link frame), 'mass' (kg), 'inertia' "
                  "(3x3 about the CoM, link frame) and optional limits 'lower', 'upper', 'velocity', 'effort'. "
                  "base_to_first_joint_R (3x3), _p (3): the first joint in the base frame (default identity, 0).")
      .def_static("from_bodies", [](const std::string& name, nb::list bodies, bool strict) { return from_bodies(name, bodies, strict); },
                  "name"_a, "bodies"_a, "strict_inertia"_a = false,
                  "A model from a list of body dicts as body(i) returns them (index 0 the base).")
      .def_prop_ro("name", [](const PyModel& p) { return p.named.name; }, "The model's name (URDF robot name).")
      .def_prop_ro("num_links", [](const PyModel& p) { return p.model().num_links(); }, "Links (bodies other than the base).")
      .def_prop_ro("num_bodies", [](const PyModel& p) { return p.model().num_bodies(); }, "Bodies, the base included.")
      .def_prop_ro("num_coordinates", [](const PyModel& p) { return p.model().num_coordinates(); },
                   "Moving joints n: the size of qm and um.")
      .def_prop_ro("body_names", [](const PyModel& p) { return p.named.body_names; }, "Names by body index (0: the base).")
      .def_prop_ro("joint_names", [](const PyModel& p) { return p.named.joint_names; },
                   "Name of each body's joint by body index ('' for the base).")
      .def_prop_ro("coordinate_names", [](const PyModel& p) {
            std::vector<std::string> names(std::size_t(p.model().num_coordinates()));
            for (int i = 1; i < p.model().num_bodies(); ++i)
              if (p.model().body(i).moves()) names[std::size_t(p.model().body(i).coordinate)] = p.named.joint_names[std::size_t(i)];
            return names;
          }, "The moving joints' names in coordinate order (the order of qm).")
      .def_prop_ro("parents", [](const PyModel& p) {
            std::vector<int> v;
            for (int i = 0; i < p.model().num_bodies(); ++i) v.push_back(p.model().body(i).parent);
            return v;
          }, "Parent body of each body (-1 for the base).")
      .def_prop_ro("joint_types", [](const PyModel& p) {
            std::vector<std::string> v;
            for (int i = 0; i < p.model().num_bodies(); ++i) v.push_back(joint_type_name(p.model().body(i).joint));
            return v;
          }, "'fixed', 'revolute' or 'prismatic' per body (the base: 'fixed').")
      .def_prop_ro("coordinates", [](const PyModel& p) {
            std::vector<int> v;
            for (int i = 0; i < p.model().num_bodies(); ++i) v.push_back(p.model().body(i).coordinate);
            return v;
          }, "Index into qm of each body's joint (-1: fixed).")
      .def_prop_ro("masses", [](const PyModel& p) {
            return stacked(p.model().num_bodies(), 1, {std::size_t(p.model().num_bodies())},
                           [&](int i, double* o) { *o = p.model().body(i).mass; });
          }, "Mass of each body (kg), shape (num_bodies,).")
      .def_prop_ro("inertias", [](const PyModel& p) {
            const std::size_t n = std::size_t(p.model().num_bodies());
            return stacked(int(n), 9, {n, 3, 3}, [&](int i, double* o) { put_matrix3(p.model().body(i).inertia, o); });
          }, "Inertia of each body about its CoM in its CoM frame (kg m^2), shape (num_bodies, 3, 3).")
      .def_prop_ro("total_mass", [](const PyModel& p) { return p.model().total_mass(); }, "Sum of the masses (kg).")
      .def_prop_ro("limits", [](const PyModel& p) {
            const int n = p.model().num_coordinates();
            Eigen::MatrixXd l(4, n);  // rows lower, upper, velocity, effort; in coordinate order
            for (int i = 1; i < p.model().num_bodies(); ++i) {
              const Body<double>& b = p.model().body(i);
              if (b.moves()) l.col(b.coordinate) << b.limits.lower, b.limits.upper, b.limits.velocity, b.limits.effort;
            }
            nb::dict d;
            const Eigen::VectorXd lower = l.row(0), upper = l.row(1), velocity = l.row(2), effort = l.row(3);
            d["lower"] = owned(lower, {std::size_t(n)});
            d["upper"] = owned(upper, {std::size_t(n)});
            d["velocity"] = owned(velocity, {std::size_t(n)});
            d["effort"] = owned(effort, {std::size_t(n)});
            return d;
          }, "Joint limits in coordinate order: dict of 'lower', 'upper' (rad or m), 'velocity', 'effort' arrays "
             "(n,); inf where the model has none.")
      .def_prop_ro("end_effector", [](const PyModel& p) {
            Eigen::Matrix<double, 9, 1> R;
            put_matrix3(p.end_effector.R, R.data());
            return nb::make_tuple(owned(R, {3, 3}), owned(p.end_effector.p, {3}));
          }, "(R, p): the end-effector frame in the last body's CoM frame (a DH arm's; identity, 0 otherwise).")
      .def("body", [](const PyModel& p, int i) {
            if (i < 0 || i >= p.model().num_bodies())
              throw nb::index_error(("body " + std::to_string(i) + " of a model of " + std::to_string(p.model().num_bodies()) + " bodies").c_str());
            return body_dict(p, i);
          }, "i"_a,
          "Body i as a dict: name, joint_name, parent, joint, coordinate, axis (joint frame), R_joint/p_joint "
          "(joint frame in the parent's CoM frame at q = 0), R_com/p_com (CoM frame in the moved joint frame), "
          "mass, inertia, lower, upper, velocity, effort (SPART's robot struct, docs/conventions.md).")
      .def("__getstate__", &model_state)
      .def("__setstate__", [](PyModel& self, nb::tuple state) {
            // checked again (a pickle is input like any other), its warnings given when it was first built
            std::string name;
            nb::list bodies;
            if (nb::len(state) != 3 || !nb::try_cast(state[0], name) || !nb::try_cast(state[1], bodies))
              throw ModelError("not the state of a pickled spart.Model");
            PyModel restored = from_bodies(name, bodies, false, false);
            const Eigen::VectorXd e = input(state[2], "end_effector", 12).vec();
            restored.end_effector.R = Eigen::Map<const Matrix3<double>>(e.data());
            restored.end_effector.p = e.tail<3>();
            new (&self) PyModel(std::move(restored));
          })
      .def("__repr__", [](const PyModel& p) {
        return "spart.Model('" + p.named.name + "': " + std::to_string(p.model().num_links()) + " links, " +
               std::to_string(p.model().num_coordinates()) + " coordinates, " +
               nb::cast<std::string>(nb::str("{:.6g}").attr("format")(p.model().total_mass())) + " kg)";
      });

  m.def("nps_arm", &nps_arm_model,
        "The NPS Floating Spacecraft Simulator's planar 4-joint arm on its base (SPART paper Sec. 4.1; "
        "docs/nps_fss.md), with its end-effector frame.");

  nb::class_<PyData> data(m, "Data",
                     "The workspace of every algorithm for one model's sizes: build it once per model (it allocates "
                     "here, never in a call) and pass it to each call. The arrays a call returns are the workspace's "
                     "own, read-only, and overwritten by the next call of the same function: copy() one to keep it.");
  data.def(nb::init<const PyModel&>(), "model"_a)
      .def_prop_ro("num_bodies", [](const PyData& d) { return d.num_bodies; }, "Bodies of the model it was made for.")
      .def_prop_ro("num_coordinates", [](const PyData& d) { return d.num_coordinates; },
                   "Coordinates of the model it was made for.");
  bind_data_views(data);
}

}  // namespace spart::python
