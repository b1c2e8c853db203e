#include "core/weld_joint.h"

namespace talus::core {

namespace {
constexpr int kPairs[3][2] = {{1, 2}, {2, 0}, {0, 1}};  // (axis of i, axis of j) of each row
}

WeldJoint::WeldJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P)
    : i_(i), j_(j), sPi_(local_point(bi, P)), sPj_(local_point(bj, P)) {
  for (int a = 0; a < 3; ++a) {
    ei_.col(a) = local_vector(bi, Vec3::Unit(a));
    ej_.col(a) = local_vector(bj, Vec3::Unit(a));
  }
}

void WeldJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out.head<3>() = s[j_].point(sPj_) - s[i_].point(sPi_);
  for (int r = 0; r < 3; ++r)
    out(3 + r) = (s[i_].A * ei_.col(kPairs[r][0])).dot(s[j_].A * ej_.col(kPairs[r][1]));
}

void WeldJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  point_jacobian(i_, s[i_].A * sPi_, j_, s[j_].A * sPj_, out.topRows<3>());
  for (int r = 0; r < 3; ++r)
    dot_jacobian(i_, MovingVector(s[i_], ei_.col(kPairs[r][0])), j_, MovingVector(s[j_], ej_.col(kPairs[r][1])), out, 3 + r);
}

void WeldJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  out.head<3>() = point_gamma(s[i_], MovingVector(s[i_], sPi_), s[j_], MovingVector(s[j_], sPj_));
  for (int r = 0; r < 3; ++r)
    out(3 + r) = dot_gamma(s[i_], MovingVector(s[i_], ei_.col(kPairs[r][0])), s[j_], MovingVector(s[j_], ej_.col(kPairs[r][1])));
}

}  // namespace talus::core

namespace talus::core {
std::optional<TreeJoint> WeldJoint::tree_joint(const std::vector<Body>&) const { return TreeJoint{j_, i_, {}}; }
}  // namespace talus::core
