// spart/bench/bench.hpp - `spart bench`: times the O(n) dynamics and its neighbours on chains,
// generated models and URDF files, beside Pinocchio when built with it (docs/performance.md).
// Host code (Google Benchmark underneath); not part of the header-only core.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace benchmark {
class State;
}

namespace spart::bench {

/// One input state for a model with nq coordinates (deterministic: the same for every library).
struct State {
  Eigen::Matrix3d R0;
  Eigen::Vector3d r0;
  Eigen::VectorXd qm, um, umdot, taum;
  Eigen::Matrix<double, 6, 1> u0, u0dot, tau0;
  Eigen::Vector3d tip_offset;  ///< end-effector point in the last body's CoM frame
};
State make_state(int nq, const Eigen::Vector3d& tip_offset);

/// What a timed case is: model (chain<n> or a file stem), coordinates, algorithm, scalar,
/// path (fixed or dynamic sizes) and library (spart or pinocchio).
struct CaseInfo {
  std::string model;
  int n = 0;
  std::string algo, scalar, path, library;
  std::string name() const;  ///< model/algo/scalar/path/library, what --filter matches
};

struct Case {
  using Body = std::function<void(benchmark::State&)>;
  CaseInfo info;
  Body body;
};

struct Result {
  CaseInfo info;
  double median_ns = 0, min_ns = 0, max_ns = 0;  ///< per call, over the rounds
  long long calls = 0;                            ///< timed calls in all rounds
};

struct Options {
  std::vector<std::string> models;  ///< URDF or JSON files: the runtime-sized path
  bool sweep = true;                ///< the chains (fixed sizes) and the generated models
  std::string filter;               ///< ECMAScript regex on CaseInfo::name(); empty = all
  double min_time = 0.05;           ///< seconds per case and round
  int rounds = 5;                   ///< interleaved rounds (each case once per round)
  long long iterations = 0;         ///< calls per case and round; 0: as many as min_time takes.
                                    ///< Fixed counts make runs comparable under callgrind.
  bool strict_inertia = false;      ///< load models with the strict mass-property check
  bool with_float = true;           ///< float beside double
  bool pinocchio = true;            ///< beside Pinocchio, when built with it
  bool progress = true;             ///< count the timed cases on stderr
};

/// The cases compiled in at fixed sizes (the chain sweep and the generated models), and
/// Pinocchio's beside them when built with it (a message per disagreement in `errors`).
void add_compiled_cases(std::vector<Case>& cases, bool with_float, std::vector<std::string>& errors);
/// The runtime-sized path: the 7-joint chain, and a URDF or JSON model file (false with a
/// message in `errors` when it does not load).
void add_dynamic_chain(std::vector<Case>& cases, bool with_float);
bool add_file_cases(std::vector<Case>& cases, const std::string& path, bool strict_inertia, bool with_float,
                    std::vector<std::string>& errors);

template <class Scalar> const char* scalar_name();
template <> inline const char* scalar_name<double>() { return "double"; }
template <> inline const char* scalar_name<float>() { return "float"; }

/// Whether this `spart` was built with Pinocchio beside it (-DSPART_BENCH_PINOCCHIO=ON).
bool pinocchio_available();
std::string pinocchio_version();

/// Runs `spart bench`: returns the exit status (0, 1 bad input/disagreement, 2 usage).
int run(const Options& options, const std::string& format);

}  // namespace spart::bench
