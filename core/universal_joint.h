// Classical universal joint (Anderson & Pandy; docs/equations.md, "Universal joints", Eqs. 10, 15, 19): the joint centre P is
// shared by both bodies and the axes s_i (body i) and s_j (body j) keep their initial angle.
//   Φ = { r_j + s_j^P - r_i - s_i^P ; s_i·s_j - s_i0·s_j0 }       (4 equations)
#pragma once
#include "core/constraint.h"

namespace talus::core {

// the geometry of a (classical or modified) universal joint in body coordinates
struct UniversalGeometry {
  int i = -1, j = -1;     // body i (carries s_i, P_i), body j (carries s_j, P_j)
  Vec3 sPi, sPj;          // P_i in body i, P_j in body j
  Vec3 si, sj;            // unit axes in their bodies
};

// P_j, P_i, s_j, s_i as attachments (poses.csv <joint>.Pj.x.., the renderer's link frame)
std::vector<Constraint::Attachment> universal_attachments(const UniversalGeometry& g);

class UniversalJoint final : public Constraint {
 public:
  // P, s_i, s_j in global coordinates at the initial configuration
  UniversalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& s_i, const Vec3& s_j);
  // from a geometry whose P_i and P_j coincide at the initial configuration
  explicit UniversalJoint(const UniversalGeometry& g, double c0);
  std::string_view type() const override { return "universal"; }
  int rows() const override { return 4; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override;
  std::vector<Attachment> attachments() const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  const UniversalGeometry& geometry() const { return g_; }

 private:
  UniversalGeometry g_;
  double c0_;  // s_i0·s_j0
};

}  // namespace talus::core
