// spart: the command line (docs/cli.md).
//   spart info MODEL [--json]                       bodies, joints, masses, limits, coordinates
//   spart eval MODEL --state STATE.json [--what ..]  SPART's quantities at one state, as JSON
//   spart linearize MODEL --state STATE.json --dt H [--integrator rk4|semi-implicit-euler]
//                   [--floating-base] [--thrust-frame inertial|body] [--wrench-frame inertial|body]
//                                                     x_next, A, B of one step
//   spart codegen MODEL --name NAME -o FILE.hpp      a header that builds the fixed-size model
//   spart bench [--model FILE] [--filter RE] [--json|--csv]  timings (docs/performance.md)
// MODEL is a URDF file (.urdf, docs/urdf.md) or a SPART robot struct as JSON (the layout of
// SPART's reference files). Exit status: 0 success, 1 bad input (message on stderr), 2 bad usage.
#include "spart/io/codegen.hpp"
#include "spart/io/evaluate.hpp"
#include "spart/io/load.hpp"
#include "spart/version.hpp"
#ifdef SPART_HAVE_BENCH
#include "spart/bench/bench.hpp"
#endif

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

constexpr int kBadInput = 1;

const char* joint_type(spart::JointType t) {
  switch (t) {
    case spart::JointType::revolute: return "revolute";
    case spart::JointType::prismatic: return "prismatic";
    case spart::JointType::fixed: return "fixed";
  }
  return "unknown";
}

/// s without the spaces around it.
std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t"), last = s.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

/// The keys `spart eval --what` takes, comma-separated.
std::string output_key_list() {
  std::string list;
  for (const std::string& k : spart::io::output_keys()) list += (list.empty() ? "" : ",") + k;
  return list;
}

/// --dt: a positive, finite number of seconds (CLI11's own range check prints 300 digits).
CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || end == value.c_str() || *end != '\0' || !(v > 0) || !std::isfinite(v))
          return "must be a positive number of seconds, not '" + value + "'";
        return "";
      },
      "SECONDS > 0");
}

/// Exit status after writing the result: 1 when standard output could not take it (a full disk).
int finish_output() {
  std::cout.flush();
  std::fflush(stdout);
  if (!std::cout || std::ferror(stdout)) {
    std::fprintf(stderr, "spart: cannot write to standard output\n");
    return kBadInput;
  }
  return 0;
}

/// The model of MODEL, or false with the message printed.
bool quiet = false;  // --quiet: no warnings

bool load_model(const std::string& path, const spart::io::UrdfOptions& options, spart::io::NamedModel& named) {
  auto loaded = spart::io::load_model_file(path, options);
  if (!loaded.ok()) {
    std::fprintf(stderr, "spart: %s\n", loaded.error.c_str());  // the error names the file
    return false;
  }
  if (!quiet)
    for (const std::string& w : loaded.warnings) std::fprintf(stderr, "spart: warning: %s: %s\n", path.c_str(), w.c_str());
  named = std::move(loaded.value);
  return true;
}

/// A JSON number, or null when it is not finite (JSON has no infinity).
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json describe(const spart::io::NamedModel& named) {
  const spart::ModelXd& m = named.model;
  nlohmann::json bodies = nlohmann::json::array();
  double mass = 0;
  for (int b = 0; b < m.num_bodies(); ++b) {
    const auto& body = m.body(b);
    const auto k = static_cast<std::size_t>(b);
    nlohmann::json j = {{"index", b},
                        {"name", k < named.body_names.size() ? named.body_names[k] : ""},
                        {"parent", body.parent},
                        {"mass", body.mass}};
    mass += body.mass;
    if (b > 0) {
      j["joint"] = {{"name", k < named.joint_names.size() ? named.joint_names[k] : ""},
                    {"type", joint_type(body.joint)},
                    {"axis", {body.axis.x(), body.axis.y(), body.axis.z()}},
                    {"coordinate", body.coordinate},
                    {"limits",
                     {{"lower", number(body.limits.lower)},
                      {"upper", number(body.limits.upper)},
                      {"velocity", number(body.limits.velocity)},
                      {"effort", number(body.limits.effort)}}}};
    }
    bodies.push_back(std::move(j));
  }
  std::vector<std::string> names(static_cast<std::size_t>(m.num_coordinates()));
  for (int b = 1; b < m.num_bodies(); ++b)  // one pass: a 100,000-link chain is listed in seconds
    if (m.body(b).coordinate >= 0)
      names[static_cast<std::size_t>(m.body(b).coordinate)] =
          named.joint_names.size() > static_cast<std::size_t>(b) ? named.joint_names[static_cast<std::size_t>(b)] : std::to_string(b);
  nlohmann::json coordinates = names;
  return {{"name", named.name},
          {"links", m.num_links()},
          {"degrees_of_freedom", {{"base", 6}, {"joints", m.num_coordinates()}, {"total", 6 + m.num_coordinates()}}},
          {"mass", mass},
          {"coordinates", coordinates},
          {"bodies", bodies}};
}

void print_info(const nlohmann::json& d) {
  std::printf("%s: %d links, %d joint coordinates (+6 of the base), mass %.6g kg\n",
              d["name"].get<std::string>().c_str(), d["links"].get<int>(), d["degrees_of_freedom"]["joints"].get<int>(),
              d["mass"].get<double>());
  // Columns as wide as their longest entry; coordinates numbered from 0, as in --json and C++.
  // Limits in the joint's units: rad, rad/s, N m (revolute) or m, m/s, N (prismatic).
  // Each row: body, name, parent, joint, type, axis, q, mass, and the limits last (not padded).
  using Row = std::array<std::string, 9>;
  std::vector<Row> rows = {{"body", "name", "parent", "joint", "type", "axis", "q", "mass [kg]",
                            "limits: lower upper [rad|m], velocity [rad/s|m/s], effort [N m|N]"}};
  const auto format = [](const char* f, double v) {
    char text[64];
    std::snprintf(text, sizeof text, f, v);
    return std::string(text);
  };
  for (const auto& b : d["bodies"]) {
    Row r{std::to_string(b["index"].get<int>()), b["name"].get<std::string>(), std::to_string(b["parent"].get<int>()),
          "(base)", "", "", "", format("%.6g", b["mass"].get<double>()), ""};
    if (b.contains("joint")) {
      const auto& j = b["joint"];
      const auto& a = j["axis"];
      const int q = j["coordinate"].get<int>();
      r[3] = j["name"].get<std::string>();
      r[4] = j["type"].get<std::string>();
      r[5] = "(" + format("%.3g", a[0].get<double>()) + ", " + format("%.3g", a[1].get<double>()) + ", " +
             format("%.3g", a[2].get<double>()) + ")";
      r[6] = q < 0 ? "-" : std::to_string(q);
      for (const char* k : {"lower", "upper", "velocity", "effort"}) {
        const auto& v = j["limits"][k];
        r[8] += (r[8].empty() ? "" : " ") + (v.is_null() ? std::string(std::string(k) == "lower" ? "-inf" : "inf")
                                                         : format("%g", v.get<double>()));
      }
    }
    rows.push_back(std::move(r));
  }
  std::array<std::size_t, 8> width{};
  for (const Row& r : rows)
    for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
  for (const Row& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < width.size(); ++c) line += r[c] + std::string(width[c] - r[c].size() + 1, ' ');
    line += r[8];
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::printf("%s\n", line.c_str());
  }
  std::printf("coordinates (qm order, from 0):");
  int k = 0;
  for (const auto& c : d["coordinates"]) std::printf(" %d:%s", k++, c.get<std::string>().c_str());
  std::printf("\n");
}

int info(const std::string& model_path, const spart::io::UrdfOptions& options, bool json) {
  spart::io::NamedModel named;
  if (!load_model(model_path, options, named)) return kBadInput;
  const nlohmann::json d = describe(named);
  if (json)  // names are bytes from the file: invalid UTF-8 is replaced, not a crash
    std::cout << d.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  else
    print_info(d);
  return finish_output();
}

/// The state file in SPART's names (a message on stderr and false when it cannot be used).
bool read_state(const std::string& state_path, const spart::ModelXd& model, spart::io::Inputs& inputs) {
  std::ifstream in(state_path);
  if (!in) {
    std::fprintf(stderr, "spart: %s: cannot read the state\n", state_path.c_str());
    return false;
  }
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of range (1e999)
    std::fprintf(stderr, "spart: %s: not valid JSON: %s\n", state_path.c_str(), e.what());
    return false;
  }
  const auto read = spart::io::inputs_from_json(state, model);
  if (!read.ok()) {
    std::fprintf(stderr, "spart: %s: %s\n", state_path.c_str(), read.error.c_str());
    return false;
  }
  inputs = read.value;
  return true;
}

int eval(const std::string& model_path, const spart::io::UrdfOptions& options, const std::string& state_path,
         std::vector<std::string> what) {
  for (std::string& key : what) {  // a usage error, found before any input is read
    key = trimmed(key);            // "t0, r_com" names t0 and r_com
    if (std::find(spart::io::output_keys().begin(), spart::io::output_keys().end(), key) == spart::io::output_keys().end()) {
      std::fprintf(stderr, "spart: --what: unknown output '%s' (the outputs: %s)\n", key.c_str(), output_key_list().c_str());
      return 2;
    }
  }
  spart::io::NamedModel named;
  if (!load_model(model_path, options, named)) return kBadInput;
  spart::io::Inputs inputs;
  if (!read_state(state_path, named.model, inputs)) return kBadInput;
  const auto out = spart::io::outputs_to_json(spart::io::evaluate(named.model, inputs), what);
  if (!out.ok()) {
    std::fprintf(stderr, "spart: --what: %s\n", out.error.c_str());
    return 2;
  }
  std::cout << out.value.dump() << "\n";
  return finish_output();
}

int linearize(const std::string& model_path, const spart::io::UrdfOptions& options, const std::string& state_path, double h,
              const std::string& integrator, bool floating_base, const spart::ForceFrames& frames) {
  spart::io::NamedModel named;
  if (!load_model(model_path, options, named)) return kBadInput;
  spart::io::Inputs inputs;
  if (!read_state(state_path, named.model, inputs)) return kBadInput;
  const bool euler = integrator != "rk4";  // semi-implicit-euler, or euler, its older name (CLI11 checked the set)
  auto out = spart::io::linearize_to_json(named.model, inputs, h,
                                          euler ? spart::StepIntegrator::semi_implicit_euler : spart::StepIntegrator::rk4,
                                          frames);
  if (!out.ok()) {
    std::fprintf(stderr, "spart: %s: %s\n", state_path.c_str(), out.error.c_str());
    return kBadInput;
  }
  if (floating_base) {  // the base is not actuated: B with respect to the joint torques alone
    for (auto& row : out.value["B"]) row.erase(row.begin(), row.begin() + 6);
  }
  std::cout << out.value.dump() << "\n";
  return finish_output();
}

int codegen(const std::string& model_path, const spart::io::UrdfOptions& options, const std::string& name,
            const std::string& output) {
  if (const std::string why = spart::io::why_not_cpp_identifier(name); !why.empty()) {
    std::fprintf(stderr, "spart: --name: %s (it names the generated namespace)\n", why.c_str());
    return 2;
  }
  spart::io::NamedModel named;
  if (!load_model(model_path, options, named)) return kBadInput;
  const std::string source = std::filesystem::path(model_path).filename().string();
  const auto generated = spart::io::generate_model_header(named, name, source);
  if (!generated.ok()) {
    std::fprintf(stderr, "spart: %s: %s\n", model_path.c_str(), generated.error.c_str());
    return kBadInput;
  }
  const std::string& header = generated.value;
  if (output == "-") {
    std::cout << header;
    return finish_output();
  }
  const std::string temporary = output + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << header;
    if (!out.flush()) {
      std::fprintf(stderr, "spart: %s: cannot write\n", output.c_str());
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return kBadInput;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, output, ec);  // a reader never sees half a header
  if (ec) {
    std::fprintf(stderr, "spart: %s: cannot write: %s\n", output.c_str(), ec.message().c_str());
    std::filesystem::remove(temporary, ec);
    return kBadInput;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spart: kinematics and dynamics of spacecraft with robotic arms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("spart ") + spart::version, "print the version and exit");
  std::string model;
  bool json = false;
  spart::io::UrdfOptions urdf;
  const std::string model_help = "URDF file (.urdf) or SPART robot struct (.json)";
  // Mass properties (docs/urdf.md): the default loads what real robot files contain, with a
  // warning per link, as validate() accepts it by default; --strict-inertia refuses it.
  // --spart-inertia names the default and is accepted so that older command lines keep working.
  auto mass_property_flags = [](CLI::App* cmd, bool& strict) {
    cmd->add_flag("--strict-inertia", strict,
                  "refuse point masses, inertias that are only positive semi-definite or violate the triangle "
                  "inequality, and inertia on massless links (by default they load, with a warning for each)");
    cmd->add_flag("--spart-inertia", "load mass properties as SPART does: the default (kept for old command lines)");
  };
  CLI::App* info_cmd = app.add_subcommand("info", "bodies, joints, masses, limits and the order of the coordinates");
  info_cmd->add_option("MODEL", model, model_help)->required();
  info_cmd->add_flag("--json", json, "print JSON instead of a table");
  mass_property_flags(info_cmd, urdf.strict_mass_properties);
  info_cmd->add_flag("-q,--quiet", quiet, "do not print warnings about the model");

  std::string state;
  std::vector<std::string> what;
  CLI::App* eval_cmd = app.add_subcommand("eval", "SPART's kinematic and dynamic quantities at one state, as JSON");
  eval_cmd->add_option("MODEL", model, model_help)->required();
  eval_cmd->add_option("--state", state, "state in SPART's names (R0 r0 qm u0 um u0dot umdot wF0 wFm tau0 taum)")
      ->required();
  eval_cmd->add_option("--what", what, "only these outputs, comma-separated: " + output_key_list())->delimiter(',');
  mass_property_flags(eval_cmd, urdf.strict_mass_properties);
  eval_cmd->add_flag("-q,--quiet", quiet, "do not print warnings about the model");

  double dt = 0;
  std::string integrator = "rk4";
  CLI::App* linearize_cmd = app.add_subcommand(
      "linearize", "one plant step with the state's forces held, and its linearization A, B, as JSON");
  linearize_cmd->add_option("MODEL", model, model_help)->required();
  linearize_cmd->add_option("--state", state, "state in SPART's names (R0 r0 qm u0 um tau0 taum wF0 wFm)")->required();
  linearize_cmd->add_option("--dt", dt, "step length (s, > 0)")->required()->check(positive_seconds());
  bool floating_base = false;
  linearize_cmd->add_option("--integrator", integrator,
                            "rk4 (the plant's step) or semi-implicit-euler (euler is the same)")
      ->check(CLI::IsMember({"rk4", "semi-implicit-euler", "euler"}))
      ->capture_default_str();
  linearize_cmd->add_flag("--floating-base", floating_base,
                          "a free-floating base: B has the joint-torque columns only (the base force is not an input)");
  std::string thrust_frame = "inertial", wrench_frame = "inertial";
  linearize_cmd->add_option("--thrust-frame", thrust_frame,
                            "where tau0's force is fixed: inertial, or body (the base frame: thrusters turn with the base)")
      ->check(CLI::IsMember({"inertial", "body"}))
      ->capture_default_str();
  linearize_cmd->add_option("--wrench-frame", wrench_frame,
                            "where wF0, wFm are fixed: inertial, or body (each in its body's frame, turning with it)")
      ->check(CLI::IsMember({"inertial", "body"}))
      ->capture_default_str();
  mass_property_flags(linearize_cmd, urdf.strict_mass_properties);
  linearize_cmd->add_flag("-q,--quiet", quiet, "do not print warnings about the model");

  std::string name, output;
  CLI::App* codegen_cmd =
      app.add_subcommand("codegen", "write a C++ header that builds the fixed-size model (no parsing at run time)");
  codegen_cmd->add_option("MODEL", model, model_help)->required();
  codegen_cmd->add_option("--name", name, "C++ namespace of the generated model")->required();
  codegen_cmd->add_option("-o,--output", output, "header to write ('-' for standard output)")->required();
  mass_property_flags(codegen_cmd, urdf.strict_mass_properties);
  codegen_cmd->add_flag("-q,--quiet", quiet, "do not print warnings about the model");

#ifdef SPART_HAVE_BENCH
  spart::bench::Options bench;
  bool bench_csv = false, no_sweep = false, no_float = false, no_pinocchio = false;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "time kinematics, Jacobian, H, C, inverse and forward dynamics (docs/performance.md)");
  bench_cmd->add_option("--model", bench.models, "also time this URDF or JSON model (runtime-sized path); repeatable");
  bench_cmd->add_flag("--no-sweep", no_sweep, "skip the chains and the generated models (only --model files)");
  bench_cmd->add_option("--filter", bench.filter, "only cases whose name matches (regex on model/algo/scalar/path/library)");
  bench_cmd->add_option("--min-time", bench.min_time, "seconds per case and round")
      ->check(CLI::Range(1e-4, 60.0))->capture_default_str();
  bench_cmd->add_option("--rounds", bench.rounds, "interleaved rounds (median, min and max over them)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  bench_cmd->add_option("--iterations", bench.iterations,
                         "fixed calls per case and round instead of --min-time (for instruction counts, "
                         "scripts/bench-counts)")
      ->check(CLI::Range(1LL, 1000000000LL));
  bench_cmd->add_flag("--json", json, "print one JSON object");
  bench_cmd->add_flag("--csv", bench_csv, "print CSV (one row per case)");
  bench_cmd->add_flag("--no-float", no_float, "double only");
  bench_cmd->add_flag("--no-pinocchio", no_pinocchio, "spart only, also when built with Pinocchio");
  mass_property_flags(bench_cmd, bench.strict_inertia);
  bench_cmd->add_flag("-q,--quiet", quiet, "do not print the progress count");
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // --help exits 0; a bad command line exits 2
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (info_cmd->parsed()) return info(model, urdf, json);
    if (codegen_cmd->parsed()) return codegen(model, urdf, name, output);
    if (linearize_cmd->parsed()) {
      const auto frame = [](const std::string& f) { return f == "body" ? spart::ForceFrame::body : spart::ForceFrame::inertial; };
      return linearize(model, urdf, state, dt, integrator, floating_base,
                       spart::ForceFrames{frame(thrust_frame), frame(wrench_frame)});
    }
#ifdef SPART_HAVE_BENCH
    if (bench_cmd->parsed()) {
      if (json && bench_csv) {
        std::fprintf(stderr, "spart bench: --json and --csv exclude each other\n");
        return 2;
      }
      bench.sweep = !no_sweep;
      bench.with_float = !no_float;
      bench.pinocchio = !no_pinocchio;
      bench.progress = !quiet;
      const int status = spart::bench::run(bench, json ? "json" : bench_csv ? "csv" : "table");
      const int written = finish_output();
      return status != 0 ? status : written;
    }
#endif
    return eval(model, urdf, state, what);
  } catch (const std::exception& e) {  // the loaders report errors; this is the last line of defence
    std::fprintf(stderr, "spart: %s\n", e.what());
    return kBadInput;
  }
}
