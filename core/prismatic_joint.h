// Prismatic (translational) and the line shared with the cylindrical joint (docs/equations.md,
// "More joints"). Body i slides along the axis s, fixed in both bodies; d = P_i - P_j.
//   line (4 equations): s_i·u_j = 0, s_i·w_j = 0 (the axes stay parallel), d·u_j = 0, d·w_j = 0
//   (P_i stays on the axis of body j), u_j, w_j ⊥ s fixed in body j
//   prismatic (5): the line and u_i·w_j = 0 (no turn about the axis), u_i = u_j at the start
#pragma once
#include "core/constraint.h"

namespace talus::core {

struct AxisLine {
  int i = -1, j = -1;
  Vec3 sPi, sPj;      // P in body i, in body j
  Vec3 si, ui;        // the axis and a perpendicular in body i
  Vec3 uj, wj;        // perpendiculars of the axis in body j
  AxisLine(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& axis);
  // the line's four rows
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const;
  std::vector<Constraint::Attachment> attachments() const;
  // the joint's translation coordinate d·s (s the axis as body j carries it; 0 at the start, P on
  // both bodies) and its rate d/dt (d·s) = ḋ·s + d·(ω_j × s)
  double translation(const State& s) const;
  double translation_rate(const State& s) const;
};

class PrismaticJoint final : public Constraint {
 public:
  PrismaticJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& axis) : l_(i, bi, j, bj, P, axis) {}
  std::string_view type() const override { return "prismatic"; }
  int rows() const override { return 5; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override { return {l_.i, l_.j}; }
  std::vector<Attachment> attachments() const override { return l_.attachments(); }
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  std::vector<std::string> output_names() const override { return {"translation_m", "rate_m_s"}; }
  void outputs(const State& s, double* out) const override;  // d·s_j from the start, and its rate
  const AxisLine& line() const { return l_; }

 private:
  AxisLine l_;
};

}  // namespace talus::core
