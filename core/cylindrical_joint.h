// Cylindrical joint (docs/equations.md, "More joints"): body i slides along and turns about the
// axis s fixed in both bodies; the four equations of the line (core/prismatic_joint.h).
#pragma once
#include "core/prismatic_joint.h"
#include "core/universal_joint.h"

namespace talus::core {

class CylindricalJoint final : public Constraint {
 public:
  CylindricalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& axis)
      : l_(i, bi, j, bj, P, axis), Q0_(initial_relative_rotation(bi, bj)) {}
  std::string_view type() const override { return "cylindrical"; }
  int rows() const override { return 4; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override { l_.phi(s, out); }
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override { l_.jacobian(s, out); }
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override { l_.gamma(s, out); }
  std::vector<int> bodies() const override { return {l_.i, l_.j}; }
  std::vector<Attachment> attachments() const override { return l_.attachments(); }
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  // its two coordinates and their rates: the turn about the axis since the start (docs/equations.md,
  // "Joint coordinates", as a revolute's) and the translation along it (as a prismatic's)
  std::vector<std::string> output_names() const override { return {"angle_deg", "rate_deg_s", "translation_m", "rate_m_s"}; }
  void outputs(const State& s, double* out) const override;

 private:
  AxisLine l_;
  Mat3 Q0_;  // A_j0ᵀ A_i0
};

}  // namespace talus::core
