// Prints Eigen's static and heap alignment under the build's compiler and flags: the
// layout of every Eigen member of robodyn's types (read by CMakeLists.txt).
#include <Eigen/Core>

#include <cstdio>

int main() { std::printf("%d;%d", EIGEN_MAX_STATIC_ALIGN_BYTES, EIGEN_MAX_ALIGN_BYTES); }
