#include "core/spherical_joint.h"

namespace talus::core {

SphericalJoint::SphericalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P)
    : i_(i), j_(j), sPi_(local_point(bi, P)), sPj_(local_point(bj, P)) {}

SphericalJoint::SphericalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P_i, const Vec3& P_j)
    : i_(i), j_(j), sPi_(local_point(bi, P_i)), sPj_(local_point(bj, P_j)) {}

void SphericalJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out = s[j_].point(sPj_) - s[i_].point(sPi_);
}

void SphericalJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  point_jacobian(i_, s[i_].A * sPi_, j_, s[j_].A * sPj_, out);
}

void SphericalJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out = point_gamma(s[i_], MovingVector(s[i_], sPi_), s[j_], MovingVector(s[j_], sPj_));
}

std::vector<int> SphericalJoint::bodies() const { return {i_, j_}; }

std::vector<Constraint::Attachment> SphericalJoint::attachments() const {
  return {{"Pj", j_, sPj_, false}, {"Pi", i_, sPi_, false}};
}

Eigen::MatrixXd SphericalJoint::allowed_motions(const State& s, int nv) const {
  // body i turns freely about P (body j at rest): three rotations
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 3);
  const Vec3 P = s[j_].point(sPj_);
  for (int a = 0; a < 3; ++a) rotation_motion(s, i_, Vec3::Unit(a), P, m.col(a));
  return m;
}

}  // namespace talus::core

namespace talus::core {
// a ball about P (fixed in body j)
std::optional<TreeJoint> SphericalJoint::tree_joint(const std::vector<Body>& b) const {
  Screw ball;
  ball.point = initial_point(b[static_cast<size_t>(j_)], sPj_);
  ball.ball = true;
  return TreeJoint{j_, i_, {ball}};
}
}  // namespace talus::core
