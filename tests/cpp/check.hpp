// A minimal test harness: CHECK macros count failures and print file:line; main returns
// the count through `robodyn_test::exit_code()`.
#pragma once

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <Eigen/Core>

namespace robodyn_test {

inline int& failures() {
  static int n = 0;
  return n;
}

inline void fail(const char* file, int line, const std::string& what) {
  ++failures();
  std::cerr << file << ":" << line << ": FAILED: " << what << "\n";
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

inline int exit_code() {
  if (failures() == 0) {
    std::cout << "all checks passed\n";
    return 0;
  }
  std::cerr << failures() << " check(s) failed\n";
  return 1;
}

}  // namespace robodyn_test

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
