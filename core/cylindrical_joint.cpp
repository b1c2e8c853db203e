#include "core/cylindrical_joint.h"

#include <numbers>

#include "core/joint_coordinates.h"

namespace talus::core {

Eigen::MatrixXd CylindricalJoint::allowed_motions(const State& s, int nv) const {
  // body i translates along the axis and turns about it (body j at rest)
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 2);
  const Vec3 axis = s[l_.j].A * l_.uj.cross(l_.wj);
  m.block<3, 1>(col_r(l_.i), 0) = axis;
  rotation_motion(s, l_.i, axis, s[l_.j].point(l_.sPj), m.col(1));
  return m;
}

void CylindricalJoint::outputs(const State& s, double* out) const {
  const BodyState &bi = s[l_.i], &bj = s[l_.j];
  const Vec3 a = l_.uj.cross(l_.wj);  // the axis in body j
  const double deg = 180.0 / std::numbers::pi;
  out[0] = angle_about(a, l_.uj, relative_rotation(bi, bj, Q0_) * l_.uj) * deg;
  out[1] = (bi.w - bj.w).dot(bj.A * a) * deg;
  out[2] = l_.translation(s);
  out[3] = l_.translation_rate(s);
}

}  // namespace talus::core

namespace talus::core {
// a turn about the axis (fixed in body j) through P and a slide along it
std::optional<TreeJoint> CylindricalJoint::tree_joint(const std::vector<Body>& b) const {
  const Body& bj = b[static_cast<size_t>(l_.j)];
  const Vec3 a = initial_vector(bj, l_.uj.cross(l_.wj)), P = initial_point(bj, l_.sPj);
  return TreeJoint{l_.j, l_.i, {Screw{a, P, false}, Screw{a, P, true}}};
}
}  // namespace talus::core
