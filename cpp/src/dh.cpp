#include "robodyn/dh.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace robodyn::dh {
namespace {

Placement rot_z(double t) { return {Eigen::AngleAxisd(t, Vector3d::UnitZ()).toRotationMatrix(), Vector3d::Zero()}; }
Placement rot_x(double t) { return {Eigen::AngleAxisd(t, Vector3d::UnitX()).toRotationMatrix(), Vector3d::Zero()}; }
Placement trans(double x, double y, double z) { return {Matrix3d::Identity(), Vector3d(x, y, z)}; }
Placement operator*(const Placement& a, const Placement& b) { return {a.R * b.R, a.R * b.p + a.p}; }

}  // namespace

Model build(const std::vector<Row>& rows, Convention convention, const Vector3d& gravity) {
  Model model("base");
  model.set_gravity(gravity);
  std::string parent = "base";
  // standard: joint i turns about z_{i-1}, frame i = Rz(theta) Tz(d) Tx(a) Rx(alpha) after it;
  // modified: joint i sits at Rx(alpha) Tx(a) from frame i-1, frame i = Rz(theta) Tz(d) after it
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const std::string n = std::to_string(i + 1);
    if (!std::isfinite(r.a) || !std::isfinite(r.alpha) || !std::isfinite(r.d) || !std::isfinite(r.theta))
      throw ModelError("DH row " + n + ": parameters must be finite");
    Placement joint, body;  // joint frame in the previous DH frame, DH frame i in the moving joint frame
    if (convention == Convention::Standard) {
      body = rot_z(r.theta) * trans(0, 0, r.d) * trans(r.a, 0, 0) * rot_x(r.alpha);
    } else {
      joint = rot_x(r.alpha) * trans(r.a, 0, 0);
      body = rot_z(r.theta) * trans(0, 0, r.d);
    }
    model.add_body("link" + n, parent, "joint" + n, r.type, Vector3d::UnitZ(), joint, r.inertia, r.limits, body);
    parent = "link" + n;
  }
  return model;
}

}  // namespace robodyn::dh
