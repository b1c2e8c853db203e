#include "core/constant_angle.h"

namespace talus::core {

ConstantAngle::ConstantAngle(int i, const Body& bi, int j, const Body& bj, const Vec3& axis) : i_(i), j_(j) {
  Vec3 u, w;
  perpendicular_pair(axis, u, w);
  ai_ = local_vector(bi, u);
  bj_ = local_vector(bj, w);  // w = axis × u
  c0_ = u.dot(w);             // 0 by construction; kept so the equation reads like Eq. 22
}

void ConstantAngle::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out(0) = (s[i_].A * ai_).dot(s[j_].A * bj_) - c0_;
}

void ConstantAngle::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  dot_jacobian(i_, MovingVector(s[i_], ai_), j_, MovingVector(s[j_], bj_), out, 0);
}

void ConstantAngle::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out(0) = dot_gamma(s[i_], MovingVector(s[i_], ai_), s[j_], MovingVector(s[j_], bj_));
}

std::vector<int> ConstantAngle::bodies() const { return {i_, j_}; }

std::vector<Constraint::Attachment> ConstantAngle::attachments() const { return {}; }  // no point to draw at

Eigen::MatrixXd ConstantAngle::allowed_motions(const State& s, int nv) const {
  // body i translates freely and turns about the two directions that keep a_i·b_j: a_i and b_j
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 5);
  for (int a = 0; a < 3; ++a) m(col_r(i_) + a, a) = 1.0;
  rotation_motion(s, i_, s[i_].A * ai_, s[i_].r, m.col(3));
  rotation_motion(s, i_, s[j_].A * bj_, s[i_].r, m.col(4));
  return m;
}

}  // namespace talus::core
