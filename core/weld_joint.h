// Weld (docs/equations.md, "More joints"): two bodies rigidly joined. Point P coincides in both
// (3 equations, Eq. 2's form) and the triads (x, y, z) of the global frame at the initial
// configuration, fixed in each body, keep their relative orientation: y_i·z_j = z_i·x_j = x_i·y_j = 0
// (3 dot-product equations, full rank near the initial orientation).
#pragma once
#include "core/constraint.h"

namespace talus::core {

class WeldJoint final : public Constraint {
 public:
  WeldJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P);
  std::string_view type() const override { return "weld"; }
  int rows() const override { return 6; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override { return {i_, j_}; }
  std::vector<Attachment> attachments() const override { return {{"Pj", j_, sPj_, false}, {"Pi", i_, sPi_, false}}; }
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State&, int nv) const override { return Eigen::MatrixXd::Zero(nv, 0); }

 private:
  int i_, j_;
  Vec3 sPi_, sPj_;
  Mat3 ei_, ej_;  // the initial global axes in body i and in body j (columns)
};

}  // namespace talus::core
