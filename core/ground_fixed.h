// Ground-fixed body: its centre of mass and orientation stay at their initial values (6 equations).
//   Φ = { r - r0 ; h·k0 ; k·f0 ; f·h0 } with f, h, k the body's axes and f0, h0, k0 their initial values.
#pragma once
#include "core/constraint.h"

namespace talus::core {

class GroundFixed final : public Constraint {
 public:
  GroundFixed(int body, const Body& b);
  std::string_view type() const override { return "ground_fixed"; }
  int rows() const override { return 6; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override;
  std::vector<Attachment> attachments() const override;
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;

 private:
  int k_;
  Vec3 r0_;
  Mat3 A0_;  // initial axes f0, h0, k0 as columns
};

}  // namespace talus::core
