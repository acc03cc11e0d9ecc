// What robodyn_bench and pinocchio_bench share, so that both measure the same way: the
// command line, the seeded input pools, the median timing loop and the report.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bench {

/// The algorithms, in report order.
inline const std::vector<std::string> kAlgorithms = {
    "rnea", "gravity_torque", "nonlinear_effects", "crba", "aba", "forward_dynamics", "jacobian", "kinetic_energy",
    "rk4_step", "rnea_derivatives", "forward_dynamics_derivatives"};

/// One robot of the command line: NAME=PATH.urdf and the options given before it.
struct RobotSpec {
  std::string name, path;
  std::string root, tip, frame;      // empty: the URDF root, the whole tree, the last moving link
  std::vector<std::string> locked;   // joints welded at q = 0
  bool floating = false;             // a free-flyer moves the root link (nq = nv + 1)
};

struct Options {
  bool json = false;
  int reps = 200;         // timed samples per (robot, algorithm); the median is reported
  int pool = 64;          // precomputed inputs, cycled through
  std::uint64_t seed = 1;
  std::vector<int> chains;  // built-in random chains (robodyn_bench only)
  long calls = -1;          // >= 0: run each algorithm this many times, untimed (instruction counts)
  std::string only;         // not empty: this algorithm alone
  std::vector<RobotSpec> robots;
};

inline std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) parts.push_back(item);
  return parts;
}

/// Parses the command line; robot options (--root --tip --lock --frame) apply to the next
/// NAME=PATH only. Exits with the usage text on --help or a bad argument.
inline Options parse(int argc, char** argv, const char* usage) {
  Options o;
  RobotSpec next;
  auto fail = [&](const std::string& why) {
    std::fprintf(stderr, "%s%s%s", why.c_str(), why.empty() ? "" : "\n\n", usage);
    std::exit(why.empty() ? 0 : 2);
  };
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) fail(arg + " needs a value");
      return argv[++k];
    };
    auto positive = [&](const std::string& text) {
      char* end = nullptr;
      const long n = std::strtol(text.c_str(), &end, 10);
      if (*end != '\0' || n <= 0) fail(arg + " needs a positive integer, got '" + text + "'");
      return static_cast<int>(n);
    };
    if (arg == "--help" || arg == "-h") fail("");
    else if (arg == "--json") o.json = true;
    else if (arg == "--reps") o.reps = positive(value());
    else if (arg == "--pool") o.pool = positive(value());
    else if (arg == "--seed") {
      const std::string text = value();
      char* end = nullptr;
      o.seed = std::strtoull(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || text[0] == '-')
        fail("--seed needs a non-negative integer, got '" + text + "'");
    }
    else if (arg == "--calls") o.calls = positive(value());
    else if (arg == "--only") o.only = value();
    else if (arg == "--chains") for (const std::string& n : split(value(), ',')) o.chains.push_back(positive(n));
    else if (arg == "--root") next.root = value();
    else if (arg == "--tip") next.tip = value();
    else if (arg == "--frame") next.frame = value();
    else if (arg == "--lock") next.locked = split(value(), ',');
    else if (arg == "--floating") next.floating = true;
    else if (arg == "--panda") {
      next.name = "panda";
      next.path = value();
      next.locked = {"panda_finger_joint1", "panda_finger_joint2"};
      o.robots.push_back(next);
      next = RobotSpec{};
    } else if (arg.rfind("--", 0) != 0 && arg.find('=') != std::string::npos) {
      next.name = arg.substr(0, arg.find('='));
      next.path = arg.substr(arg.find('=') + 1);
      if (next.name.empty() || next.path.empty()) fail("expected NAME=PATH.urdf, got '" + arg + "'");
      o.robots.push_back(next);
      next = RobotSpec{};
    } else {
      fail("unknown argument '" + arg + "'");
    }
  }
  return o;
}

/// splitmix64: a tiny generator whose stream is the same on every platform and compiler.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// Inputs precomputed for a robot with n coordinates: pool entries of q, qd, qdd, tau.
struct Pool {
  std::vector<Eigen::VectorXd> q, qd, qdd, tau;
  int size() const { return static_cast<int>(q.size()); }
};

/// The pool depends only on (n, size, seed), so both libraries see the same inputs.
inline Pool make_pool(int n, int size, std::uint64_t seed) {
  Rng rng(seed);
  auto draw = [&](double scale) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = rng.uniform(-scale, scale);
    return x;
  };
  Pool p;
  for (int k = 0; k < size; ++k) {
    p.q.push_back(draw(M_PI));
    p.qd.push_back(draw(2.0));
    p.qdd.push_back(draw(5.0));
    p.tau.push_back(draw(10.0));
  }
  return p;
}

/// The configuration of a floating robot (a free-flyer first, then 1-dof joints) from a pool
/// entry of nv numbers t: the base at the position t[0:3] turned by the rotation vector t[3:6]
/// (quaternion x, y, z, w), the joints at t[6:]. Both libraries read the same configurations.
inline Eigen::VectorXd floating_configuration(const Eigen::VectorXd& t) {
  const Eigen::Vector3d w = t.segment<3>(3);
  const double angle = w.norm();
  const Eigen::Quaterniond r(Eigen::AngleAxisd(angle, angle > 0.0 ? Eigen::Vector3d(w / angle) : Eigen::Vector3d::UnitZ()));
  Eigen::VectorXd q(t.size() + 1);
  q << t.head<3>(), r.x(), r.y(), r.z(), r.w(), t.tail(t.size() - 6);
  return q;
}

/// Makes the compiler assume `value` is read, so the call producing it cannot be dropped.
template <class T>
inline void keep(const T& value) {
  asm volatile("" : : "m"(value) : "memory");
}

struct Timing {
  double median_ns = 0.0, min_ns = 0.0;
  long calls_per_sample = 0;
};

/// Median time per call of `call(k)`, k cycling through the pool: a warm-up of at least
/// 10 ms, then `reps` samples, each timing a batch of whole pool cycles that lasts >= 20 us.
template <class Call>
Timing time_calls(Call&& call, int pool, int reps) {
  using clock = std::chrono::steady_clock;
  auto run = [&](long calls) {
    const auto t0 = clock::now();
    for (long c = 0, k = 0; c < calls; ++c) {
      call(static_cast<int>(k));
      if (++k == pool) k = 0;
    }
    return std::chrono::duration<double, std::nano>(clock::now() - t0).count();
  };
  // warm-up, which also estimates the cost of one call
  long warm_calls = 0;
  double warm_ns = 0.0;
  while (warm_ns < 1e7) {
    warm_ns += run(pool);
    warm_calls += pool;
  }
  const double estimate = warm_ns / static_cast<double>(warm_calls);
  const long cycles = std::max(1L, static_cast<long>(std::ceil(2e4 / (estimate * pool))));
  Timing t;
  t.calls_per_sample = cycles * pool;
  std::vector<double> per_call(reps);
  for (double& s : per_call) s = run(t.calls_per_sample) / static_cast<double>(t.calls_per_sample);
  std::sort(per_call.begin(), per_call.end());
  t.median_ns = reps % 2 ? per_call[reps / 2] : 0.5 * (per_call[reps / 2 - 1] + per_call[reps / 2]);
  t.min_ns = per_call.front();
  return t;
}

// Fingerprints of results, sums of |x|: equal fingerprints show that both libraries computed
// the same thing. The mass matrix counts its upper triangle only (Pinocchio fills only that).
inline double fingerprint(double x) { return std::abs(x); }
inline double fingerprint(const Eigen::VectorXd& x) { return x.cwiseAbs().sum(); }
inline double fingerprint(const Eigen::Matrix<double, 6, Eigen::Dynamic>& J) { return J.cwiseAbs().sum(); }
inline double fingerprint(const Eigen::MatrixXd& M) {
  double s = 0.0;
  for (Eigen::Index j = 0; j < M.cols(); ++j) s += M.col(j).head(j + 1).cwiseAbs().sum();
  return s;
}

/// Two matrices of a derivatives algorithm, counted in full (they are not symmetric), in any storage order.
struct Derivatives {
  const double* first;
  const double* second;
  Eigen::Index size;
};
template <class Matrix>
Derivatives derivatives(const Matrix& first, const Matrix& second) {
  return {first.data(), second.data(), first.size()};
}
inline double fingerprint(const Derivatives& d) {
  using Entries = Eigen::Map<const Eigen::VectorXd>;
  return Entries(d.first, d.size).cwiseAbs().sum() + Entries(d.second, d.size).cwiseAbs().sum();
}

struct Result {
  std::string robot;
  int dof = 0;
  std::string algorithm;
  Timing timing;
  double check = 0.0;  // sum of the fingerprints over the pool, computed outside the timing
};

/// Times `call(k)` (which returns the algorithm's result for pool entry k) after summing the
/// fingerprints of its results over the pool. With o.calls >= 0 it runs o.calls calls untimed
/// instead, so that an instruction counter sees a known number of calls (bench/gate.py).
template <class Call>
Result measure(const std::string& robot, int dof, const std::string& algorithm, int pool, const Options& o,
               Call&& call) {
  Result r{robot, dof, algorithm, {}, 0.0};
  for (int k = 0; k < pool; ++k) r.check += fingerprint(call(k));
  if (o.calls < 0) {
    r.timing = time_calls([&](int k) { keep(call(k)); }, pool, o.reps);
    return r;
  }
  for (long c = 0; c < o.calls; ++c) keep(call(static_cast<int>(c % pool)));
  r.timing.calls_per_sample = o.calls;
  return r;
}

inline void print_table(const std::vector<Result>& results, const Options& o, const char* library) {
  std::printf("%s: median ns/call (%d samples, pool of %d inputs, seed %llu)\n", library, o.reps, o.pool,
              static_cast<unsigned long long>(o.seed));
  std::printf("%-12s %4s  %-28s %12s %12s\n", "robot", "dof", "algorithm", "median ns", "min ns");
  for (const Result& r : results)
    std::printf("%-12s %4d  %-28s %12.1f %12.1f\n", r.robot.c_str(), r.dof, r.algorithm.c_str(), r.timing.median_ns,
                r.timing.min_ns);
}

inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

inline void print_json(const std::vector<Result>& results, const Options& o, const char* library) {
  std::printf("{\"library\": %s, \"reps\": %d, \"pool\": %d, \"seed\": %llu, \"results\": [",
              json_string(library).c_str(), o.reps, o.pool, static_cast<unsigned long long>(o.seed));
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    std::printf("%s\n  {\"robot\": %s, \"dof\": %d, \"algorithm\": %s, \"ns\": %.2f, \"min_ns\": %.2f, "
                "\"calls_per_sample\": %ld, \"check\": %.17g}",
                k ? "," : "", json_string(r.robot).c_str(), r.dof, json_string(r.algorithm).c_str(),
                r.timing.median_ns, r.timing.min_ns, r.timing.calls_per_sample, r.check);
  }
  std::printf("\n]}\n");
}

inline void report(const std::vector<Result>& results, const Options& o, const char* library) {
  if (o.json)
    print_json(results, o, library);
  else
    print_table(results, o, library);
}

}  // namespace bench
