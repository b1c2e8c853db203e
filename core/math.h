// Small vector helpers shared by the core: skew matrices and Euler parameters (docs/equations.md, "Conventions").
#pragma once
#include <Eigen/Dense>

namespace talus::core {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;

// ã: the skew-symmetric matrix with ã b = a × b
inline Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// A = (e0² - eᵀe) I + 2 e eᵀ + 2 e0 ẽ for p = (e0, e); p need not be unit (it is normalized first)
inline Mat3 rotation_from_euler(const Vec4& p_in) {
  const Vec4 p = p_in / p_in.norm();
  const double e0 = p(0);
  const Vec3 e = p.tail<3>();
  return (e0 * e0 - e.squaredNorm()) * Mat3::Identity() + 2.0 * e * e.transpose() + 2.0 * e0 * skew(e);
}

// ṗ = ½ [ -eᵀ ; e0 I - ẽ ] ω with ω in global coordinates
inline Vec4 euler_rate(const Vec4& p, const Vec3& omega) {
  const double e0 = p(0);
  const Vec3 e = p.tail<3>();
  Vec4 pd;
  pd(0) = -0.5 * e.dot(omega);
  pd.tail<3>() = 0.5 * (e0 * omega - e.cross(omega));
  return pd;
}

// Euler parameters of a rotation matrix (Shepperd's method; e0 >= 0)
Vec4 euler_from_rotation(const Mat3& A);

}  // namespace talus::core
