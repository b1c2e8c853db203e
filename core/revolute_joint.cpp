#include "core/revolute_joint.h"

#include <numbers>

#include "core/joint_coordinates.h"

namespace talus::core {

RevoluteJoint::RevoluteJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& axis)
    : i_(i), j_(j), sPi_(local_point(bi, P)), sPj_(local_point(bj, P)), si_(local_vector(bi, axis)) {
  Vec3 u, w;
  perpendicular_pair(axis, u, w);
  uj_ = local_vector(bj, u);
  wj_ = local_vector(bj, w);
  Q0_ = rotation_from_euler(bj.p0).transpose() * rotation_from_euler(bi.p0);
}

void RevoluteJoint::outputs(const State& s, double* out) const {
  const BodyState &bi = s[i_], &bj = s[j_];
  const Vec3 a = uj_.cross(wj_);  // the axis in body j
  const double deg = 180.0 / std::numbers::pi;
  out[0] = angle_about(a, uj_, relative_rotation(bi, bj, Q0_) * uj_) * deg;
  out[1] = (bi.w - bj.w).dot(bj.A * a) * deg;
}

void RevoluteJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState &bi = s[i_], &bj = s[j_];
  out.head<3>() = bj.point(sPj_) - bi.point(sPi_);
  const Vec3 si = bi.A * si_;
  out(3) = si.dot(bj.A * uj_);
  out(4) = si.dot(bj.A * wj_);
}

void RevoluteJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  const BodyState &bi = s[i_], &bj = s[j_];
  point_jacobian(i_, bi.A * sPi_, j_, bj.A * sPj_, out.topRows<3>());
  const MovingVector si(bi, si_), uj(bj, uj_), wj(bj, wj_);
  dot_jacobian(i_, si, j_, uj, out, 3);
  dot_jacobian(i_, si, j_, wj, out, 4);
}

void RevoluteJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState &bi = s[i_], &bj = s[j_];
  out.head<3>() = point_gamma(bi, MovingVector(bi, sPi_), bj, MovingVector(bj, sPj_));
  const MovingVector si(bi, si_), uj(bj, uj_), wj(bj, wj_);
  out(3) = dot_gamma(bi, si, bj, uj);
  out(4) = dot_gamma(bi, si, bj, wj);
}

std::vector<int> RevoluteJoint::bodies() const { return {i_, j_}; }

std::vector<Constraint::Attachment> RevoluteJoint::attachments() const {
  return {{"Pj", j_, sPj_, false}, {"Pi", i_, sPi_, false}, {"sj", j_, uj_.cross(wj_), true}, {"si", i_, si_, true}};
}

Eigen::MatrixXd RevoluteJoint::allowed_motions(const State& s, int nv) const {
  // body i turns about its axis through P (body j at rest)
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 1);
  rotation_motion(s, i_, s[i_].A * si_, s[j_].point(sPj_), m.col(0));
  return m;
}

}  // namespace talus::core

namespace talus::core {
// a turn about the axis (fixed in body j) through P
std::optional<TreeJoint> RevoluteJoint::tree_joint(const std::vector<Body>& b) const {
  const Body& bj = b[static_cast<size_t>(j_)];
  return TreeJoint{j_, i_, {Screw{initial_vector(bj, uj_.cross(wj_)), initial_point(bj, sPj_), false}}};
}
}  // namespace talus::core
