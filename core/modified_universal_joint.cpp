#include "core/modified_universal_joint.h"

namespace talus::core {

ModifiedUniversalJoint::ModifiedUniversalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P_j,
                                               const Vec3& P_i, const Vec3& s_i, const Vec3& s_j)
    : g_{i, j, local_point(bi, P_i), local_point(bj, P_j), local_vector(bi, s_i), local_vector(bj, s_j)} {
  const Vec3 d0 = P_j - P_i;
  l_ = d0.norm();
  c_ij_ = s_i.dot(s_j);
  c_id_ = s_i.dot(d0);
  c_jd_ = s_j.dot(d0);
  if (l_ < kMinLinkLength) classical_.emplace(g_, c_ij_);
  Q0_ = initial_relative_rotation(bi, bj);
}

void ModifiedUniversalJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  if (classical_) return classical_->phi(s, out);
  const BodyState &bi = s[g_.i], &bj = s[g_.j];
  const Vec3 d = bj.point(g_.sPj) - bi.point(g_.sPi);
  const Vec3 si = bi.A * g_.si, sj = bj.A * g_.sj;
  out(0) = (d.dot(d) - l_ * l_) / (2.0 * l_);   // Eq. 25 (row 1 scaled by 1/2l), rows as corrected in docs/equations.md, "Universal joints"
  out(1) = si.dot(sj) - c_ij_;
  out(2) = si.dot(d) - c_id_;
  out(3) = sj.dot(d) - c_jd_;
}

void ModifiedUniversalJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  if (classical_) return classical_->jacobian(s, out);
  const BodyState &bi = s[g_.i], &bj = s[g_.j];
  const Vec3 sPi = bi.A * g_.sPi, sPj = bj.A * g_.sPj;
  const Vec3 d = bj.r + sPj - bi.r - sPi;
  const MovingVector si(bi, g_.si), sj(bj, g_.sj);
  // D_d = [-I, s̃_i^P, I, -s̃_j^P] so that ḋ = D_d v; aᵀ D_d added into a row, block by block
  const Mat3 Si = skew(sPi), Sj = skew(sPj);
  auto add_dd = [&](int row, const Vec3& a) {
    out.block<1, 3>(row, col_r(g_.i)) -= a.transpose();
    out.block<1, 3>(row, col_w(g_.i)) += a.transpose() * Si;
    out.block<1, 3>(row, col_r(g_.j)) += a.transpose();
    out.block<1, 3>(row, col_w(g_.j)) -= a.transpose() * Sj;
  };
  add_dd(0, d / l_);                                                    // row 1: 2dᵀ D_d / 2l
  dot_jacobian(g_.i, si, g_.j, sj, out, 1);                         // row 2
  add_dd(2, si.a);                                                      // row 3: s_iᵀ D_d - dᵀ s̃_i ω_i
  out.block<1, 3>(2, col_w(g_.i)) += si.a.cross(d).transpose();
  add_dd(3, sj.a);                                                      // row 4: s_jᵀ D_d - dᵀ s̃_j ω_j
  out.block<1, 3>(3, col_w(g_.j)) += sj.a.cross(d).transpose();
}

void ModifiedUniversalJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  if (classical_) return classical_->gamma(s, out);
  const BodyState &bi = s[g_.i], &bj = s[g_.j];
  const MovingVector sPi(bi, g_.sPi), sPj(bj, g_.sPj), si(bi, g_.si), sj(bj, g_.sj);
  const Vec3 d = bj.r + sPj.a - bi.r - sPi.a;
  const Vec3 dd = bj.rd + sPj.ad - bi.rd - sPi.ad;
  const Vec3 gd = point_gamma(bi, sPi, bj, sPj);  // ω̃_i ṡ_i^P - ω̃_j ṡ_j^P, the bias of d̈
  out(0) = (d.dot(gd) - dd.dot(dd)) / l_;                                          // Eq. 32 row 1, / 2l
  out(1) = dot_gamma(bi, si, bj, sj);                                               // row 2
  out(2) = -d.dot(bi.w.cross(si.ad)) - 2.0 * dd.dot(si.ad) + si.a.dot(gd);          // row 3 (fixed)
  out(3) = -d.dot(bj.w.cross(sj.ad)) - 2.0 * dd.dot(sj.ad) + sj.a.dot(gd);          // row 4 (fixed)
}

std::vector<int> ModifiedUniversalJoint::bodies() const { return {g_.i, g_.j}; }

std::vector<Constraint::Attachment> ModifiedUniversalJoint::attachments() const { return universal_attachments(g_); }

Eigen::MatrixXd ModifiedUniversalJoint::allowed_motions(const State& s, int nv) const {
  if (classical_) return classical_->allowed_motions(s, nv);
  // body j at rest: the link and body i turn together about s_j through P_j, and body i turns
  // about s_i through P_i (the link's other end)
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 2);
  rotation_motion(s, g_.i, s[g_.j].A * g_.sj, s[g_.j].point(g_.sPj), m.col(0));
  rotation_motion(s, g_.i, s[g_.i].A * g_.si, s[g_.i].point(g_.sPi), m.col(1));
  return m;
}

}  // namespace talus::core

namespace talus::core {
// the link turns about s_j through P_j, body i about s_i through P_i at the link's other end
std::optional<TreeJoint> ModifiedUniversalJoint::tree_joint(const std::vector<Body>& b) const { return universal_tree_joint(g_, b); }
}  // namespace talus::core
