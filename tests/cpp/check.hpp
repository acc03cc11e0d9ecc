// A minimal test harness. A test is a named function run by `robodyn_test::run(name, fn)` (or
// `RUN(fn)`, named after the function); CHECK macros print file:line and the running test's name
// on failure; a test fails when one of its checks fails or it throws. main returns
// `robodyn_test::exit_code()`, which prints the closing line "N passed, M failed" (CI reads it).
#pragma once

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <utility>

#include <Eigen/Core>

namespace robodyn_test {

/// The tests run so far and the failed checks of the one running.
struct Tally {
  std::string test;  // the running test; empty between tests
  int failed_checks = 0;
  int passed = 0;
  int failed = 0;
  bool failed_outside = false;  // a check failed outside every test
};

inline Tally& tally() {
  static Tally t;
  return t;
}

inline void fail(const char* file, int line, const std::string& what) {
  Tally& t = tally();
  ++t.failed_checks;
  if (t.test.empty()) t.failed_outside = true;
  std::cerr << file << ":" << line << ": FAILED in test '" << (t.test.empty() ? "(outside any test)" : t.test)
            << "': " << what << "\n";
}

/// Runs `test()` as the test `name`: it passes when none of its checks fails and it throws nothing.
template <typename Test>
void run(const std::string& name, Test&& test) {
  Tally& t = tally();
  t.test = name;
  const int before = t.failed_checks;
  try {
    std::forward<Test>(test)();
  } catch (const std::exception& e) {
    fail(__FILE__, __LINE__, std::string("uncaught exception: ") + e.what());
  } catch (...) {
    fail(__FILE__, __LINE__, "uncaught exception of unknown type");
  }
  const int failed_checks = t.failed_checks - before;
  if (failed_checks == 0) {
    ++t.passed;
    std::cout << "ok      " << name << "\n";
  } else {
    ++t.failed;
    std::cout << "FAILED  " << name << " (" << failed_checks << " check(s))\n";
  }
  t.test.clear();
}

/// |a - b| <= tol * max(1, |b|), in the max norm for matrices.
template <typename A, typename B>
bool near(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol, double* err) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    *err = INFINITY;
    return false;
  }
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  *err = a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff() / scale;
  return *err <= tol;
}

inline bool near(double a, double b, double tol, double* err) {
  *err = std::abs(a - b) / std::max(1.0, std::abs(b));
  return *err <= tol;
}

inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

/// Prints "N passed, M failed" alone on a line (a check failed outside every test counts as one
/// more failed test); 0 when nothing failed, else 1.
inline int exit_code() {
  const Tally& t = tally();
  const int failed = t.failed + (t.failed_outside ? 1 : 0);
  std::cout << t.passed << " passed, " << failed << " failed\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace robodyn_test

// a test named after its function: RUN(urdf_from_file) runs urdf_from_file() as "urdf_from_file"
#define RUN(test) robodyn_test::run(#test, test)

#define CHECK(cond) \
  ((cond) ? (void)0 : robodyn_test::fail(__FILE__, __LINE__, "CHECK(" #cond ")"))

// relative closeness of two scalars or two matrices of the same shape
#define CHECK_NEAR(a, b, tol)                                                                   \
  do {                                                                                          \
    double err_;                                                                                \
    if (!robodyn_test::near((a), (b), (tol), &err_))                                            \
      robodyn_test::fail(__FILE__, __LINE__,                                                    \
                         "CHECK_NEAR(" #a ", " #b ") relative error " + robodyn_test::sci(err_) + \
                             " > " + robodyn_test::sci(tol));                                   \
  } while (0)

// `expr` throws `Exception` whose message contains `text`
#define CHECK_THROWS(expr, Exception, text)                                                          \
  do {                                                                                               \
    try {                                                                                            \
      (void)(expr);                                                                                  \
      robodyn_test::fail(__FILE__, __LINE__, "CHECK_THROWS(" #expr ") did not throw");               \
    } catch (const Exception& e_) {                                                                  \
      if (std::string(e_.what()).find(text) == std::string::npos)                                    \
        robodyn_test::fail(__FILE__, __LINE__,                                                       \
                           std::string("message '") + e_.what() + "' lacks '" + (text) + "'");       \
    } catch (const std::exception& e_) {                                                             \
      robodyn_test::fail(__FILE__, __LINE__,                                                         \
                         std::string("CHECK_THROWS(" #expr ") threw another exception: ") + e_.what()); \
    }                                                                                                \
  } while (0)
