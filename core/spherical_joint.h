// Spherical joint: point P of body i and point P of body j coincide (3 equations, Eq. 2).
#pragma once
#include "core/constraint.h"

namespace talus::core {

class SphericalJoint final : public Constraint {
 public:
  // P in global coordinates at the initial configuration
  SphericalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P);
  // P_i on body i and P_j on body j, each global at the initial configuration (an assembly makes them meet)
  SphericalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P_i, const Vec3& P_j);
  std::string_view type() const override { return "spherical"; }
  int rows() const override { return 3; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override;
  std::vector<Attachment> attachments() const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;

 private:
  int i_, j_;
  Vec3 sPi_, sPj_;  // P in body coordinates
};

}  // namespace talus::core
