#include "core/joint_damper.h"

namespace talus::core {

Vec3 JointDamper::moment(const State& s) const { return -c_ * (s[mov_].w - s[ref_].w); }

void JointDamper::add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const {
  const Vec3 m = moment(s);
  g.segment<3>(6 * mov_ + 3) += m;
  g.segment<3>(6 * ref_ + 3) -= m;
}

double JointDamper::dissipated_power(const State& s) const {
  const Vec3 w_rel = s[mov_].w - s[ref_].w;
  return -c_ * w_rel.squaredNorm();
}

void JointDamper::outputs(const State& s, double work, double* out) const {
  out[0] = enabled ? moment(s).norm() : 0.0;
  out[1] = enabled ? dissipated_power(s) : 0.0;
  out[2] = work;
}

}  // namespace talus::core
