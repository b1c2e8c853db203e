#include "core/constraint.h"

#include <cmath>

#include "core/math.h"

namespace talus::core {

void make_state(int nb, const double* q, const double* v, double t, State& s) {
  s.t = t;
  s.bodies.resize(static_cast<size_t>(nb));
  for (int k = 0; k < nb; ++k) {
    BodyState& b = s.bodies[static_cast<size_t>(k)];
    b.r = Vec3(q[7 * k], q[7 * k + 1], q[7 * k + 2]);
    const Vec4 p(q[7 * k + 3], q[7 * k + 4], q[7 * k + 5], q[7 * k + 6]);
    b.p = p / p.norm();
    b.A = rotation_from_euler(b.p);
    b.rd = Vec3(v[6 * k], v[6 * k + 1], v[6 * k + 2]);
    b.w = Vec3(v[6 * k + 3], v[6 * k + 4], v[6 * k + 5]);
  }
}

void rotation_motion(const State& s, int k, const Vec3& axis, const Vec3& point, Eigen::Ref<Eigen::VectorXd> v) {
  v.segment<3>(col_r(k)) = axis.cross(s[k].r - point);
  v.segment<3>(col_w(k)) = axis;
}

Vec3 local_point(const Body& b, const Vec3& P) { return rotation_from_euler(b.p0).transpose() * (P - b.r0); }
Vec3 local_vector(const Body& b, const Vec3& a) { return rotation_from_euler(b.p0).transpose() * a; }
Vec3 initial_point(const Body& b, const Vec3& s_local) { return b.r0 + rotation_from_euler(b.p0) * s_local; }
Vec3 initial_vector(const Body& b, const Vec3& a_local) { return rotation_from_euler(b.p0) * a_local; }

void perpendicular_pair(const Vec3& n, Vec3& u, Vec3& w) {
  // start from the global axis least aligned with n
  Vec3 e = Vec3::UnitX();
  if (std::abs(n.y()) < std::abs(n(0)) && std::abs(n.y()) <= std::abs(n.z())) e = Vec3::UnitY();
  else if (std::abs(n.z()) < std::abs(n(0))) e = Vec3::UnitZ();
  u = n.cross(e).normalized();
  w = n.cross(u);
}

void dot_jacobian(int bi, const MovingVector& ai, int bj, const MovingVector& aj, Eigen::Ref<Eigen::MatrixXd> D, int row) {
  // d/dt (a_i·a_j) = (ω_i × a_i)·a_j + a_i·(ω_j × a_j) = -(a_jᵀ ã_i) ω_i - (a_iᵀ ã_j) ω_j
  if (bi >= 0) D.block<1, 3>(row, col_w(bi)) += (ai.a.cross(aj.a)).transpose();
  if (bj >= 0) D.block<1, 3>(row, col_w(bj)) += (aj.a.cross(ai.a)).transpose();
}

double dot_gamma(const BodyState& i, const MovingVector& ai, const BodyState& j, const MovingVector& aj) {
  return -ai.a.dot(j.w.cross(aj.ad)) - aj.a.dot(i.w.cross(ai.ad)) - 2.0 * aj.ad.dot(ai.ad);
}

void point_jacobian(int bi, const Vec3& sPi, int bj, const Vec3& sPj, Eigen::Ref<Eigen::MatrixXd> rows3) {
  if (bi >= 0) {
    rows3.block<3, 3>(0, col_r(bi)) -= Mat3::Identity();
    rows3.block<3, 3>(0, col_w(bi)) += skew(sPi);
  }
  if (bj >= 0) {
    rows3.block<3, 3>(0, col_r(bj)) += Mat3::Identity();
    rows3.block<3, 3>(0, col_w(bj)) -= skew(sPj);
  }
}

Vec3 point_gamma(const BodyState& i, const MovingVector& sPi, const BodyState& j, const MovingVector& sPj) {
  return i.w.cross(sPi.ad) - j.w.cross(sPj.ad);
}

void point_dot_jacobian(int bi, const Vec3& si, int bj, const Vec3& sj, const Vec3& aj, const Vec3& d,
                        Eigen::Ref<Eigen::MatrixXd> D, int row) {
  if (bi >= 0) {
    D.block<1, 3>(row, col_r(bi)) += aj.transpose();
    D.block<1, 3>(row, col_w(bi)) += si.cross(aj).transpose();
  }
  if (bj >= 0) {
    D.block<1, 3>(row, col_r(bj)) -= aj.transpose();
    D.block<1, 3>(row, col_w(bj)) += aj.cross(d + sj).transpose();
  }
}

double point_dot_gamma(const BodyState& i, const MovingVector& si, const BodyState& j, const MovingVector& sj,
                       const MovingVector& aj) {
  const Vec3 d = i.r + si.a - j.r - sj.a;
  const Vec3 dd = i.rd + si.ad - j.rd - sj.ad;
  return -j.w.cross(aj.ad).dot(d) - 2.0 * aj.ad.dot(dd) - aj.a.dot(i.w.cross(si.ad) - j.w.cross(sj.ad));
}

}  // namespace talus::core
