// Constant-angle constraint about an axis (like the paper's Eq. 22): the relative rotation of
// body j with respect to body i about `axis` keeps its initial value (1 equation).
//   Φ = a_i·b_j - a_i0·b_j0 with a_i ⊥ axis fixed in body i and b_j = axis × a_i fixed in body j,
// the sine form, whose derivative does not vanish at the initial angle.
#pragma once
#include "core/constraint.h"

namespace talus::core {

class ConstantAngle final : public Constraint {
 public:
  ConstantAngle(int i, const Body& bi, int j, const Body& bj, const Vec3& axis);
  std::string_view type() const override { return "constant_angle"; }
  int rows() const override { return 1; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override;
  std::vector<Attachment> attachments() const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;

 private:
  int i_, j_;
  Vec3 ai_, bj_;  // body coordinates
  double c0_;
};

}  // namespace talus::core
