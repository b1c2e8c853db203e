// Revolute joint: a spherical joint at P plus the axis s of body i kept parallel to the axis of
// body j (5 equations): s_i·u_j = 0, s_i·w_j = 0 with u_j, w_j ⊥ s_j fixed in body j.
#pragma once
#include "core/constraint.h"

namespace talus::core {

class RevoluteJoint final : public Constraint {
 public:
  RevoluteJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& axis);
  std::string_view type() const override { return "revolute"; }
  int rows() const override { return 5; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override;
  std::vector<Attachment> attachments() const override;
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  // the joint coordinate (core/joint_coordinates.h): angle_deg since the file's configuration, rate_deg_s
  std::vector<std::string> output_names() const override { return {"angle_deg", "rate_deg_s"}; }
  void outputs(const State& s, double* out) const override;

 private:
  int i_, j_;
  Vec3 sPi_, sPj_;  // P in body coordinates
  Vec3 si_;         // axis in body i
  Vec3 uj_, wj_;    // perpendiculars of the axis in body j
  Mat3 Q0_;         // A_j0ᵀ A_i0 at the file's configuration
};

}  // namespace talus::core
