// libFuzzer target for the URDF loader (docs/urdf.md, "How it is checked"). Any input must
// give either a model or a message, never a crash, a hang or runaway memory; and what loads
// must be a model the algorithms can use:
//   - exactly one of value/error: a failed load has a message, a loaded one none;
//   - strict loading implies loading with the default (looser) mass-property check;
//   - a loaded model passes validate() and gives finite kinematics and a finite,
//     symmetric generalized inertia at q = 0;
//   - it gives a header (when it has a moving joint: the fixed-size algorithms need one).
#include "spart/dynamics/generalized_inertia.hpp"
#include "spart/io/codegen.hpp"
#include "spart/io/urdf.hpp"
#include "spart/kinematics/forward_kinematics.hpp"
#include "spart/model/validate.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "spart_fuzz_urdf: %s: %s\n", what, detail.c_str());
  std::abort();
}

void check_usable(const spart::io::NamedModel& named) {
  const spart::ModelXd& m = named.model;
  if (const spart::Error e = spart::validate(m, spart::ValidationOptions{false}))
    fail("loaded model is invalid", spart::io::format_error(e, named));
  spart::KinematicsData<double, spart::Dynamic, spart::Dynamic> kin(m);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_coordinates());
  spart::forward_kinematics(m, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q);
  spart::link_inertias(m, kin);
  for (int i = 0; i < m.num_bodies(); ++i)
    if (!kin.R[static_cast<std::size_t>(i)].allFinite() || !kin.r[static_cast<std::size_t>(i)].allFinite())
      fail("kinematics not finite", named.body_names[static_cast<std::size_t>(i)]);
  if (m.num_bodies() > 200) return;  // H is O(n^2): keep each run fast
  spart::DynamicsData<double, spart::Dynamic, spart::Dynamic> dyn(m);
  Eigen::MatrixXd H;
  spart::generalized_inertia(m, kin, dyn, H);
  if (!H.allFinite() || (H - H.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1 + H.cwiseAbs().maxCoeff()))
    fail("H not finite or not symmetric", named.name);
  const auto header = spart::io::generate_model_header(named, "fuzzed", "fuzz input");
  if (header.ok() == header.value.empty() || (!header.ok() && m.num_coordinates() > 0)) fail("no header", header.error);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  spart::io::UrdfOptions options;
  options.max_bytes = std::size_t(1) << 20;
  const auto loose = spart::io::model_from_urdf_string(xml, options);
  options.strict_mass_properties = true;
  const auto strict = spart::io::model_from_urdf_string(xml, options);
  for (const auto* l : {&strict, &loose})
    if (l->ok() != l->error.empty() || (!l->ok() && l->value.model.num_bodies() != 0)) fail("result inconsistent", l->error);
  if (strict.ok() && !loose.ok()) fail("strict loads but loose does not", loose.error);
  if (loose.ok()) check_usable(loose.value);
  return 0;
}
