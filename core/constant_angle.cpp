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

}  // namespace talus::core
