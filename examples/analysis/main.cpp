// spart-analysis: the workspace and manipulability tools of the SPART paper Sec. 4.2 on the
// planar exemplary arms (Table 2: N links of 0.5 m and 10 kg on a 100 kg base, joint limits
// +-90 deg for the first joint and +-115 deg for the others). Three subcommands write CSV for
// examples/analysis/plot.py (paper Fig. 5, 6 and 7) and print a summary. See docs/analysis.md.
//   workspace           fixed-vehicle reachable workspace and kinematic manipulability (Fig. 5)
//   straight-paths      straight-path workspace, base floating with zero momentum (Fig. 6)
//   manipulability      the ellipses of one configuration (Fig. 7)
#include "spart/spart.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kPlanarRows(1, 1, 0);

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_output(const std::string& path) {
  File f(std::fopen(path.c_str(), "w"));
  if (!f) std::fprintf(stderr, "spart-analysis: cannot write %s\n", path.c_str());
  return f;
}

spart::ManipulabilityOptions<double> planar_manipulability(int body, const Eigen::Vector3d& point, bool floating) {
  spart::ManipulabilityOptions<double> o;
  o.body = body;
  o.point = point;
  o.rows << 0, 0, 0, 1, 1, 0;  // v_x, v_y
  o.floating_base = floating;
  return o;
}

struct WorkspaceOptions {
  int links = 3;
  int samples = 0;   // per joint; 0: 721, 181, 51 for 2, 3, 4 links
  double cell = 0;   // m; 0: 1, 2, 4 cm for 2, 3, 4 links (fine enough grids leave no holes)
  bool floating = false;
};

/// Fixed-vehicle workspace (base held at the origin): every joint-space sample, its cell in a
/// planar grid, and the largest kinematic manipulability measure of the samples in each cell.
template <int N>
int workspace(const WorkspaceOptions& o, const std::string& output) {
  const auto arm = spart::planar_arm<double, N>();
  spart::KinematicsData<double, N> kin(arm.model);
  spart::DynamicsData<double, N> dyn(arm.model);
  spart::Manipulability<double, N> manipulability(arm.model, planar_manipulability(N, arm.end_effector.p, o.floating));
  const int samples = o.samples;  // main() fills the defaults and bounds the grid
  const double cell = o.cell;
  const spart::JointSpaceGrid<double, N> grid(arm.model, samples);
  const double reach = 0.375 + 0.5 * N + cell;  // joint 1 on the base's face, links of 0.5 m
  const int cells = static_cast<int>(std::ceil(2 * reach / cell));
  spart::OccupancyGrid<double> occupied(-reach, -reach, cell, cells, cells);
  std::vector<double> best(static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells), 0.0);
  Eigen::Matrix<double, N, 1> q;
  double km_max = 0;
  Eigen::Matrix<double, N, 1> q_best = Eigen::Matrix<double, N, 1>::Zero();
  for (long long k = 0; k < grid.size(); ++k) {
    grid.sample(k, q);
    spart::forward_kinematics(arm.model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q);
    spart::link_inertias(arm.model, kin);
    const Eigen::Vector3d p = spart::point_on_body(kin, N, arm.end_effector.p);
    const double km = manipulability.kinematic(arm.model, kin, dyn).measure;
    int i = 0, j = 0;
    if (!occupied.cell_of(p.x(), p.y(), i, j)) continue;
    occupied.mark(p.x(), p.y());
    double& b = best[static_cast<std::size_t>(j) * static_cast<std::size_t>(cells) + static_cast<std::size_t>(i)];
    b = std::max(b, km);
    if (km > km_max) {
      km_max = km;
      q_best = q;
    }
  }
  File f = open_output(output);
  if (!f) return 2;
  std::fputs("x,y,km,boundary\n", f.get());
  long long boundary = 0;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      if (!occupied.occupied(i, j)) continue;
      const bool edge = occupied.boundary(i, j);
      boundary += edge;
      std::fprintf(f.get(), "%.6f,%.6f,%.6g,%d\n", occupied.x(i), occupied.y(j),
                   best[static_cast<std::size_t>(j) * static_cast<std::size_t>(cells) + static_cast<std::size_t>(i)],
                   edge ? 1 : 0);
    }
  const double area = static_cast<double>(occupied.count()) * cell * cell;
  std::printf("fixed-vehicle workspace of the %d-link planar arm (%s)\n", N, o.floating ? "km floating" : "base held");
  std::printf("  samples         %d per joint, %lld in all\n", samples, grid.size());
  std::printf("  cells           %lld reached of %g m (%lld on the boundary): area %.3f m^2\n", occupied.count(), cell,
              boundary, area);
  std::printf("  km              max %.4f m^2 at q = [", km_max);
  for (int j = 0; j < N; ++j) std::printf("%s%.1f", j ? " " : "", q_best(j) * 180 / kPi);
  std::printf("] deg\n");
  std::printf("  written         %s\n", output.c_str());
  return 0;
}

struct PathOptions {
  int links = 4;
  int directions = 72;
  std::vector<double> joints{0.161, -0.694, -0.007, 1.578};  // the plant loop's start (first N)
  bool fixed_base = false;
  double step = 1e-3;
  double max_joint_rate = 100;
  std::string ends;
};

/// Straight paths of the end-effector from one configuration in `directions` directions of
/// the plane: the path samples (every 5 mm) and where each path stopped, and why.
template <int N>
int straight_paths(const PathOptions& o, const std::string& output) {
  const auto arm = spart::planar_arm<double, N>();
  spart::KinematicsData<double, N> kin(arm.model);
  spart::DynamicsData<double, N> dyn(arm.model);
  spart::StraightPathOptions<double> so;
  so.body = N;
  so.point = arm.end_effector.p;
  so.floating_base = !o.fixed_base;
  so.rows = kPlanarRows;
  so.step = o.step;
  so.max_joint_rate = o.max_joint_rate;
  spart::StraightPath<double, N> paths(arm.model, so);
  spart::FloatingBaseState<double, N> start, end;
  for (int j = 0; j < N; ++j) start.joint_positions(j) = o.joints[static_cast<std::size_t>(j)];

  File f = open_output(output);
  if (!f) return 2;
  File e;
  if (!o.ends.empty() && !(e = open_output(o.ends))) return 2;
  std::fprintf(f.get(), "direction,s,x,y,base_x,base_y,base_yaw");
  for (int j = 1; j <= N; ++j) std::fprintf(f.get(), ",q%d", j);
  std::fputc('\n', f.get());
  if (e) std::fputs("direction,angle,x,y,distance,stop,joint,base_x,base_y,base_yaw,max_deviation\n", e.get());
  const auto yaw = [](const spart::FloatingBaseState<double, N>& x) {
    const Eigen::Matrix3d R = x.base_rotation();
    return std::atan2(R(1, 0), R(0, 0));
  };
  int counts[5] = {0, 0, 0, 0, 0};
  double shortest = 1e300, longest = 0, worst_deviation = 0;
  for (int k = 0; k < o.directions; ++k) {
    const double angle = 2 * kPi * k / o.directions;
    const Eigen::Vector3d d(std::cos(angle), std::sin(angle), 0);
    double next = 0;
    const auto r = paths.run(arm.model, kin, dyn, start, d, end,
                             [&](double s, const spart::FloatingBaseState<double, N>& x, const Eigen::Vector3d& p,
                                 const auto&) {
                               if (s < next) return;
                               next = s + 0.005;
                               std::fprintf(f.get(), "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", k, s, p.x(), p.y(),
                                            x.base_position.x(), x.base_position.y(), yaw(x));
                               for (int j = 0; j < N; ++j) std::fprintf(f.get(), ",%.6f", x.joint_positions(j));
                               std::fputc('\n', f.get());
                             });
    std::fprintf(f.get(), "%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", k, r.distance, r.end.x(), r.end.y(),
                 end.base_position.x(), end.base_position.y(), yaw(end));
    for (int j = 0; j < N; ++j) std::fprintf(f.get(), ",%.6f", end.joint_positions(j));
    std::fputc('\n', f.get());
    if (e)
      std::fprintf(e.get(), "%d,%.6f,%.6f,%.6f,%.6f,%s,%d,%.6f,%.6f,%.6f,%.3g\n", k, angle, r.end.x(), r.end.y(),
                   r.distance, spart::to_string(r.stop), r.joint + 1, end.base_position.x(), end.base_position.y(),
                   yaw(end), r.max_deviation);
    ++counts[static_cast<int>(r.stop)];
    shortest = std::min(shortest, r.distance);
    longest = std::max(longest, r.distance);
    worst_deviation = std::max(worst_deviation, r.max_deviation);
  }
  std::printf("straight-path workspace of the %d-link planar arm (%s)\n", N,
              o.fixed_base ? "base held" : "base floating, zero momentum");
  std::printf("  start           q = [");
  for (int j = 0; j < N; ++j) std::printf("%s%.3f", j ? " " : "", o.joints[static_cast<std::size_t>(j)]);
  std::printf("] rad, %d directions, %g mm steps\n", o.directions, o.step * 1e3);
  std::printf("  stops           %d joint limit, %d singularity, %d off path, %d distance, %d failed\n",
              counts[static_cast<int>(spart::PathStop::joint_limit)], counts[static_cast<int>(spart::PathStop::singularity)],
              counts[static_cast<int>(spart::PathStop::off_path)], counts[static_cast<int>(spart::PathStop::distance)],
              counts[static_cast<int>(spart::PathStop::failed)]);
  std::printf("  path length     %.3f to %.3f m\n", shortest, longest);
  std::printf("  off the line    max %.2g m\n", worst_deviation);
  std::printf("  written         %s%s%s\n", output.c_str(), o.ends.empty() ? "" : ", ", o.ends.c_str());
  return counts[static_cast<int>(spart::PathStop::failed)] > 0 ? 1 : 0;
}

struct EllipseOptions {
  int links = 3;
  std::vector<double> joints{0.3, 1.2, 0.9};  // 2 links: the first two; 4: and 0.5
  bool floating = false;
};

/// The kinematic, static and dynamic ellipses of the end-effector at one configuration, as
/// points for plotting, and the arm's joint origins.
template <int N>
int ellipses(const EllipseOptions& o, const std::string& output) {
  const auto arm = spart::planar_arm<double, N>();
  spart::KinematicsData<double, N> kin(arm.model);
  spart::DynamicsData<double, N> dyn(arm.model);
  spart::Manipulability<double, N> manipulability(arm.model, planar_manipulability(N, arm.end_effector.p, o.floating));
  Eigen::Matrix<double, N, 1> q;
  for (int j = 0; j < N; ++j) q(j) = o.joints[static_cast<std::size_t>(j)];
  spart::forward_kinematics(arm.model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q);
  spart::link_inertias(arm.model, kin);
  const Eigen::Vector3d p = spart::point_on_body(kin, N, arm.end_effector.p);
  File f = open_output(output);
  if (!f) return 2;
  std::fputs("kind,x,y\n", f.get());
  for (int b = 1; b <= N; ++b) std::fprintf(f.get(), "arm,%.6f,%.6f\n", kin.r_joint[static_cast<std::size_t>(b)].x(),
                                            kin.r_joint[static_cast<std::size_t>(b)].y());
  std::fprintf(f.get(), "arm,%.6f,%.6f\n", p.x(), p.y());
  std::printf("manipulability of the %d-link planar arm's end-effector (%s), q = [", N,
              o.floating ? "base floating" : "base held");
  for (int j = 0; j < N; ++j) std::printf("%s%.3f", j ? " " : "", q(j));
  std::printf("] rad, at (%.3f, %.3f) m\n", p.x(), p.y());
  const char* kinds[3] = {"kinematic", "static", "dynamic"};
  const char* units[3] = {"m/s per rad/s", "N per N m", "m/s^2 per N m"};
  for (int kind = 0; kind < 3; ++kind) {
    const spart::Ellipsoid<double>& e = kind == 0   ? manipulability.kinematic(arm.model, kin, dyn)
                                        : kind == 1 ? manipulability.static_force(arm.model, kin, dyn)
                                                    : manipulability.dynamic(arm.model, kin, dyn);
    for (int i = 0; i <= 72; ++i) {
      const double t = 2 * kPi * i / 72;
      const Eigen::Vector2d u = e.axes * Eigen::Vector2d(e.semi_axes(0) * std::cos(t), e.semi_axes(1) * std::sin(t));
      std::fprintf(f.get(), "%s,%.6g,%.6g\n", kinds[kind], u.x(), u.y());
    }
    std::printf("  %-10s semi-axes %.4g, %.4g %s along (%.3f, %.3f), (%.3f, %.3f); measure %.4g\n", kinds[kind],
                e.semi_axes(0), e.semi_axes(1), units[kind], e.axes(0, 0), e.axes(1, 0), e.axes(0, 1), e.axes(1, 1),
                e.measure);
  }
  std::printf("  written         %s (ellipse points relative to the end-effector)\n", output.c_str());
  return 0;
}

template <template <int> class Run, class Options>
int dispatch(int links, const Options& o, const std::string& output) {
  switch (links) {
    case 2: return Run<2>::run(o, output);
    case 3: return Run<3>::run(o, output);
    case 4: return Run<4>::run(o, output);
    default: return 2;
  }
}
template <int N>
struct RunWorkspace {
  static int run(const WorkspaceOptions& o, const std::string& out) { return workspace<N>(o, out); }
};
template <int N>
struct RunPaths {
  static int run(const PathOptions& o, const std::string& out) { return straight_paths<N>(o, out); }
};
template <int N>
struct RunEllipses {
  static int run(const EllipseOptions& o, const std::string& out) { return ellipses<N>(o, out); }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Workspace and manipulability of the planar exemplary arms (SPART paper Sec. 4.2, Fig. 5-7)"};
  app.require_subcommand(1);
  std::string output;

  WorkspaceOptions wo;
  CLI::App* ws = app.add_subcommand("workspace", "fixed-vehicle reachable workspace with km per cell (Fig. 5)");
  ws->add_option("-n,--links", wo.links, "number of links")->check(CLI::Range(2, 4))->capture_default_str();
  ws->add_option("--samples", wo.samples, "samples per joint (default 721, 181, 51 for 2, 3, 4 links)")
      ->check(CLI::Range(2, 100000));
  ws->add_option("--cell", wo.cell, "grid cell side [m] (default 0.01, 0.02, 0.04 for 2, 3, 4 links)")
      ->check(CLI::Range(1e-4, 1.0));
  ws->add_flag("--floating", wo.floating, "km of the floating base (generalized Jacobian) instead of the base held");
  ws->add_option("-o,--output", output, "CSV: x, y, km (largest in the cell), boundary")->required();

  PathOptions po;
  CLI::App* sp = app.add_subcommand("straight-paths", "straight-path workspace, base floating (Fig. 6)");
  sp->add_option("-n,--links", po.links, "number of links")->check(CLI::Range(2, 4))->capture_default_str();
  sp->add_option("--joints", po.joints, "start joint angles [rad] (one per link)")->capture_default_str();
  sp->add_option("--directions", po.directions, "number of directions")->check(CLI::Range(1, 100000))->capture_default_str();
  sp->add_option("--step", po.step, "path length per RK4 step [m]")->check(CLI::Range(1e-6, 0.1))->capture_default_str();
  sp->add_option("--max-joint-rate", po.max_joint_rate, "singularity: joint rate per metre of path [rad/m]")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sp->add_flag("--fixed-base", po.fixed_base, "hold the base instead of letting it float");
  sp->add_option("--ends", po.ends, "CSV of the end of each path (direction, point, distance, stop reason)");
  sp->add_option("-o,--output", output, "CSV of the path samples (every 5 mm and the end)")->required();

  EllipseOptions eo;
  CLI::App* mp = app.add_subcommand("manipulability", "kinematic, static and dynamic ellipses at one configuration (Fig. 7)");
  mp->add_option("-n,--links", eo.links, "number of links")->check(CLI::Range(2, 4))->capture_default_str();
  mp->add_option("--joints", eo.joints, "joint angles [rad] (one per link)")->capture_default_str();
  mp->add_flag("--floating", eo.floating, "base floating (generalized Jacobian, H*) instead of held");
  mp->add_option("-o,--output", output, "CSV: kind (arm, kinematic, static, dynamic), x, y")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // --help exits 0; a bad command line exits 2
    return app.exit(e) == 0 ? 0 : 2;
  }
  const auto wrong_joints = [](std::size_t given, int links) {
    if (given == static_cast<std::size_t>(links)) return false;
    std::fprintf(stderr, "spart-analysis: --joints needs %d values (one per link), got %zu\n", links, given);
    return true;
  };
  if (ws->parsed()) {  // bounded work and memory: refuse grids no figure needs
    if (wo.samples == 0) wo.samples = wo.links == 2 ? 721 : wo.links == 3 ? 181 : 51;
    if (wo.cell == 0) wo.cell = wo.links == 2 ? 0.01 : wo.links == 3 ? 0.02 : 0.04;
    const double reach = 0.375 + 0.5 * wo.links, cells = std::ceil(2 * reach / wo.cell + 2);
    if (std::pow(double(wo.samples), wo.links) > 1e9 || cells * cells > 1e8) {
      std::fprintf(stderr, "spart-analysis: at most 1e9 samples (samples^links) and 1e8 cells\n");
      return 2;
    }
    return dispatch<RunWorkspace>(wo.links, wo, output);
  }
  if (sp->parsed()) {
    if (sp->get_option("--joints")->count() == 0) po.joints.resize(static_cast<std::size_t>(po.links));
    if (wrong_joints(po.joints.size(), po.links)) return 2;
    return dispatch<RunPaths>(po.links, po, output);
  }
  if (mp->get_option("--joints")->count() == 0) eo.joints.resize(static_cast<std::size_t>(eo.links), 0.5);
  if (wrong_joints(eo.joints.size(), eo.links)) return 2;
  return dispatch<RunEllipses>(eo.links, eo, output);
}
