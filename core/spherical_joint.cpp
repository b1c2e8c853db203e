#include "core/spherical_joint.h"

namespace talus::core {

SphericalJoint::SphericalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P)
    : i_(i), j_(j), sPi_(local_point(bi, P)), sPj_(local_point(bj, P)) {}

void SphericalJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out = s[j_].point(sPj_) - s[i_].point(sPi_);
}

void SphericalJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  point_jacobian(i_, s[i_].A * sPi_, j_, s[j_].A * sPj_, out);
}

void SphericalJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out = point_gamma(s[i_], MovingVector(s[i_], sPi_), s[j_], MovingVector(s[j_], sPj_));
}

}  // namespace talus::core
