// `spart bench` (docs/performance.md): the runner, the statistics and the three output formats.
#include "spart/bench/bench.hpp"

#include "pinocchio_side.hpp"
#include "spart/version.hpp"

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <unordered_map>

#include <unistd.h>

namespace spart::bench {

std::string CaseInfo::name() const { return model + "/" + algo + "/" + scalar + "/" + path + "/" + library; }

State make_state(int nq, const Eigen::Vector3d& tip_offset) {
  // A fixed, generic state: every coordinate and rate nonzero, no symmetry (a small LCG, so the
  // same numbers on every machine and for every library).
  std::uint64_t seed = 0x5eed5eedULL + static_cast<std::uint64_t>(nq);
  const auto next = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0 * 2.0 - 1.0;  // [-1, 1)
  };
  State s;
  s.R0 = Eigen::AngleAxisd(0.3 + 0.2 * next(), Eigen::Vector3d(next(), next(), 1.0).normalized()).toRotationMatrix();
  s.r0 = Eigen::Vector3d(next(), next(), next());
  const auto vec = [&](int size, double scale) {
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v(i) = scale * next();
    return v;
  };
  s.qm = vec(nq, 1.0);
  s.um = vec(nq, 0.5);
  s.umdot = vec(nq, 0.5);
  s.taum = vec(nq, 5.0);
  s.u0 = vec(6, 0.1);
  s.u0dot = vec(6, 0.1);
  s.tau0 = vec(6, 10.0);
  s.tip_offset = tip_offset;
  return s;
}

namespace {

/// Collects every timed round (the table comes at the end). Progress on stderr: a count rewritten
/// in place on a terminal, a line every 25 cases otherwise (a pipe or a log file), or nothing.
class Collector : public benchmark::BenchmarkReporter {
 public:
  explicit Collector(bool progress) : progress_(progress), terminal_(progress && isatty(fileno(stderr)) == 1) {}

  std::map<std::string, std::string> machine;
  std::unordered_map<std::string, std::vector<std::pair<double, long long>>> runs;  // name -> (ns per call, calls)
  std::vector<std::string> failures;

  bool ReportContext(const Context& context) override {
    const benchmark::CPUInfo& cpu = context.cpu_info;
    machine["num_cpus"] = std::to_string(cpu.num_cpus);
    machine["mhz_per_cpu"] = std::to_string(std::lround(cpu.cycles_per_second / 1e6));
    machine["cpu_scaling"] = cpu.scaling == benchmark::CPUInfo::ENABLED ? "enabled"
                             : cpu.scaling == benchmark::CPUInfo::DISABLED ? "disabled" : "unknown";
    std::string caches;
    for (const auto& c : cpu.caches)
      caches += (caches.empty() ? "" : ", ") + ("L" + std::to_string(c.level) + " " + c.type + " " +
                                                std::to_string(c.size / 1024) + " KiB");
    machine["caches"] = caches;
    if (!cpu.load_avg.empty()) machine["load_avg"] = std::to_string(cpu.load_avg[0]);
    return true;
  }
  void ReportRuns(const std::vector<Run>& reports) override {
    for (const Run& r : reports) {
      if (r.run_type != Run::RT_Iteration) continue;
      const std::string name = r.run_name.function_name;
#if SPART_BENCHMARK_SKIPPED  // Google Benchmark >= 1.8 renamed error_occurred
      if (r.skipped) {
        failures.push_back(name + ": " + r.skip_message);
        continue;
      }
#else
      if (r.error_occurred) {
        failures.push_back(name + ": " + r.error_message);
        continue;
      }
#endif
      if (r.iterations <= 0) continue;
      runs[name].emplace_back(r.real_accumulated_time * 1e9 / static_cast<double>(r.iterations),
                              static_cast<long long>(r.iterations));
      ++done_;
      if (terminal_) std::fprintf(stderr, "\rspart bench: %zu timed", done_);
      else if (progress_ && done_ % 25 == 0) std::fprintf(stderr, "spart bench: %zu timed\n", done_);
      std::fflush(stderr);
    }
  }
  void Finalize() override {
    if (terminal_) std::fprintf(stderr, "\n");
    else if (progress_ && done_ % 25 != 0) std::fprintf(stderr, "spart bench: %zu timed\n", done_);
  }

 private:
  bool progress_, terminal_;
  std::size_t done_ = 0;
};

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(std::min(colon + 2, line.size()));
    }
  return "unknown";
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

/// Least-squares slope of log(time) against log(n).
std::optional<double> loglog_slope(const std::vector<std::pair<int, double>>& points) {
  if (points.size() < 2) return std::nullopt;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [n, t] : points) {
    const double x = std::log(static_cast<double>(n)), y = std::log(t);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double k = static_cast<double>(points.size()), d = k * sxx - sx * sx;
  if (d <= 0) return std::nullopt;
  return (k * sxy - sx * sy) / d;
}

struct Fit {
  std::string algo, scalar, library;
  double slope;
  int points;
};

struct Summary {
  std::vector<Fit> fits;
  std::vector<nlohmann::json> crossovers;
  std::vector<nlohmann::json> ratios;
};

Summary summarize(const std::vector<Result>& results) {
  Summary s;
  // fits and crossover over the chain sweep (spart's fixed sizes; Pinocchio's are run-time sizes)
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::pair<int, double>>> sweep;
  for (const Result& r : results)
    if (r.info.model.rfind("chain", 0) == 0 && (r.info.path == "fixed" || r.info.library == "pinocchio"))
      sweep[{r.info.algo, r.info.scalar, r.info.library}].emplace_back(r.info.n, r.median_ns);
  for (auto& [key, points] : sweep) {
    std::sort(points.begin(), points.end());
    if (const auto slope = loglog_slope(points))
      s.fits.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), *slope, static_cast<int>(points.size())});
  }
  for (const char* scalar : {"double", "float"}) {
    const auto fd = sweep.find({"fd", scalar, "spart"}), hs = sweep.find({"fd_hsolve", scalar, "spart"});
    if (fd == sweep.end() || hs == sweep.end()) continue;
    std::map<int, double> dense(hs->second.begin(), hs->second.end());
    // the smallest n of the sweep from which the O(n) algorithm stays faster
    int from = -1;  // none
    for (const auto& [n, t] : fd->second) {
      const auto d = dense.find(n);
      if (d == dense.end()) continue;
      if (t >= d->second) from = -1;
      else if (from < 0) from = n;
    }
    nlohmann::json c = {{"scalar", scalar}, {"algo", "fd"}, {"versus", "fd_hsolve"}};
    c["n"] = from < 0 ? nlohmann::json(nullptr) : nlohmann::json(from);
    s.crossovers.push_back(c);
  }
  // spart / Pinocchio per case
  std::map<std::string, const Result*> pin;
  // Pinocchio has run-time sizes only: each of spart's paths is compared with it
  const auto key = [](const CaseInfo& i) { return i.model + "/" + i.algo + "/" + i.scalar; };
  for (const Result& r : results)
    if (r.info.library == "pinocchio") pin[key(r.info)] = &r;
  for (const Result& r : results)
    if (r.info.library == "spart")
      if (const auto p = pin.find(key(r.info)); p != pin.end())
        s.ratios.push_back({{"model", r.info.model}, {"n", r.info.n}, {"algo", r.info.algo}, {"scalar", r.info.scalar},
                            {"path", r.info.path}, {"ratio", r.median_ns / p->second->median_ns},
                            {"ratio_min", r.min_ns / p->second->min_ns},
                            {"pinocchio_algo", pinocchio_counterpart(r.info.algo)}});
  return s;
}

void print_table(const std::vector<Result>& results, const Summary& s, const std::map<std::string, std::string>& machine) {
  std::printf("spart bench  %s  %s\n", machine.at("date").c_str(), machine.at("cpu").c_str());
  std::printf("%-24s %3s %-12s %-6s %-7s %-9s %11s %11s %11s %11s\n", "model", "n", "algo", "scalar", "path", "library",
              "median ns", "min ns", "max ns", "calls");
  for (const Result& r : results)
    std::printf("%-24s %3d %-12s %-6s %-7s %-9s %11.1f %11.1f %11.1f %11lld\n", r.info.model.c_str(), r.info.n,
                r.info.algo.c_str(), r.info.scalar.c_str(), r.info.path.c_str(), r.info.library.c_str(), r.median_ns,
                r.min_ns, r.max_ns, r.calls);
  if (!s.fits.empty()) {
    std::printf("\nscaling over the chain sweep (log-log slope of the median)\n");
    for (const Fit& f : s.fits)
      std::printf("  %-12s %-6s %-9s %5.2f  (%d sizes)\n", f.algo.c_str(), f.scalar.c_str(), f.library.c_str(), f.slope, f.points);
  }
  for (const auto& c : s.crossovers) {
    if (c["n"].is_null())
      std::printf("\nfd (O(n)) is not faster than fd_hsolve (H + Cholesky) from any n of the sweep (%s)\n",
                  c["scalar"].get<std::string>().c_str());
    else
      std::printf("\nfd (O(n)) is faster than fd_hsolve (H + Cholesky) from n = %d on (%s)\n", c["n"].get<int>(),
                  c["scalar"].get<std::string>().c_str());
  }
  if (!s.ratios.empty()) {
    std::printf("\nspart / Pinocchio (median over median, min over min; below 1: spart is faster)\n");
    for (const auto& r : s.ratios)
      std::printf("  %-24s %-12s %-6s %-7s %6.3f %6.3f  (vs %s)\n", r["model"].get<std::string>().c_str(),
                  r["algo"].get<std::string>().c_str(), r["scalar"].get<std::string>().c_str(),
                  r["path"].get<std::string>().c_str(), r["ratio"].get<double>(), r["ratio_min"].get<double>(),
                  r["pinocchio_algo"].get<std::string>().c_str());
  }
}

void print_csv(const std::vector<Result>& results) {
  std::printf("model,n,algo,scalar,path,library,median_ns,min_ns,max_ns,calls\n");
  for (const Result& r : results)
    std::printf("%s,%d,%s,%s,%s,%s,%.3f,%.3f,%.3f,%lld\n", r.info.model.c_str(), r.info.n, r.info.algo.c_str(),
                r.info.scalar.c_str(), r.info.path.c_str(), r.info.library.c_str(), r.median_ns, r.min_ns, r.max_ns,
                r.calls);
}

void print_json(const std::vector<Result>& results, const Summary& s, const std::map<std::string, std::string>& machine) {
  nlohmann::json out;
  out["machine"] = machine;
  out["results"] = nlohmann::json::array();
  for (const Result& r : results)
    out["results"].push_back({{"model", r.info.model}, {"n", r.info.n}, {"algo", r.info.algo},
                              {"scalar", r.info.scalar}, {"path", r.info.path}, {"library", r.info.library},
                              {"median_ns", r.median_ns}, {"min_ns", r.min_ns}, {"max_ns", r.max_ns},
                              {"calls", r.calls}});
  out["fits"] = nlohmann::json::array();
  for (const Fit& f : s.fits)
    out["fits"].push_back({{"algo", f.algo}, {"scalar", f.scalar}, {"library", f.library}, {"slope", f.slope},
                           {"points", f.points}});
  out["crossover"] = s.crossovers;
  out["ratios"] = s.ratios;
  std::printf("%s\n", out.dump(2).c_str());
}

}  // namespace

int run(const Options& options, const std::string& format) {
  std::vector<Case> cases;
  std::vector<std::string> errors;
  if (options.sweep) {
    add_compiled_cases(cases, options.with_float, errors);
    add_dynamic_chain(cases, options.with_float);
  }
  for (const std::string& path : options.models)
    add_file_cases(cases, path, options.strict_inertia, options.with_float, errors);
  cases.erase(std::remove_if(cases.begin(), cases.end(),
                             [&](const Case& c) {
                               return (!options.pinocchio && c.info.library == "pinocchio") ||
                                      (!options.with_float && c.info.scalar == "float");
                             }),
              cases.end());
  for (const std::string& e : errors) std::fprintf(stderr, "spart bench: %s\n", e.c_str());
  if (!errors.empty()) return 1;
  if (!options.filter.empty()) {
    std::regex re;
    try {
      re = std::regex(options.filter);
    } catch (const std::regex_error& e) {
      std::fprintf(stderr, "spart bench: --filter '%s' is not a regular expression: %s\n", options.filter.c_str(), e.what());
      return 2;
    }
    cases.erase(std::remove_if(cases.begin(), cases.end(),
                               [&](const Case& c) { return !std::regex_search(c.info.name(), re); }),
                cases.end());
  }
  {
    std::map<std::string, int> names;
    for (const Case& c : cases)
      if (++names[c.info.name()] == 2) {
        std::fprintf(stderr,
                     "spart bench: two cases named %s (a --model file with the name of a compiled model? "
                     "add --no-sweep, or --filter one of them)\n",
                     c.info.name().c_str());
        return 2;
      }
  }
  if (cases.empty()) {
    std::fprintf(stderr, "spart bench: no case matches --filter '%s' (names look like chain1/fd/double/fixed/spart)\n",
                 options.filter.c_str());
    return 2;
  }

  // Interleaved rounds: every case once per round, so drift of a noisy machine spreads over
  // all cases instead of favouring those that ran first.
  benchmark::ClearRegisteredBenchmarks();
  for (int round = 0; round < options.rounds; ++round)
    for (const Case& c : cases) {
      auto* b = benchmark::RegisterBenchmark(c.info.name().c_str(), c.body);
      b->Repetitions(1)->Unit(benchmark::kNanosecond);
      if (options.iterations > 0) {
        b->Iterations(options.iterations);
      } else {
        b->MinTime(options.min_time);
        if (round == 0) b->MinWarmUpTime(std::min(options.min_time, 0.05));
      }
    }
  Collector collector(options.progress);
  benchmark::RunSpecifiedBenchmarks(&collector, std::string("."));
  benchmark::ClearRegisteredBenchmarks();
  for (const std::string& f : collector.failures) std::fprintf(stderr, "spart bench: %s\n", f.c_str());

  std::vector<Result> results;
  for (const Case& c : cases) {
    const auto it = collector.runs.find(c.info.name());
    if (it == collector.runs.end() || it->second.empty()) continue;
    std::vector<double> t;
    Result r;
    r.info = c.info;
    for (const auto& [ns, calls] : it->second) {
      t.push_back(ns);
      r.calls += calls;
    }
    std::sort(t.begin(), t.end());
    const std::size_t k = t.size();
    r.median_ns = k % 2 ? t[k / 2] : 0.5 * (t[k / 2 - 1] + t[k / 2]);
    r.min_ns = t.front();
    r.max_ns = t.back();
    results.push_back(r);
  }
  std::map<std::string, std::string> machine = collector.machine;
  machine["cpu"] = cpu_model();
  machine["date"] = utc_now();
  machine["compiler"] = __VERSION__;
  machine["flags"] = SPART_BENCH_FLAGS;
  machine["spart"] = spart::version;
  machine["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                     std::to_string(EIGEN_MINOR_VERSION);
  if (pinocchio_available()) machine["pinocchio"] = pinocchio_version();
  machine["rounds"] = std::to_string(options.rounds);
  machine["min_time_s"] = std::to_string(options.min_time);
  if (options.iterations > 0) machine["iterations"] = std::to_string(options.iterations);
  const Summary summary = summarize(results);
  if (format == "json") print_json(results, summary, machine);
  else if (format == "csv") print_csv(results);
  else print_table(results, summary, machine);
  return collector.failures.empty() ? 0 : 1;
}

}  // namespace spart::bench
