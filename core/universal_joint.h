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
// the coordinates of a (classical or modified) universal joint: rotations about s_j, then s_i
std::vector<std::string> universal_output_names();
void universal_outputs(const UniversalGeometry& g, const Mat3& Q0, const State& s, double* out);
Mat3 initial_relative_rotation(const Body& bi, const Body& bj);
// the tree joint of a (classical or modified) universal joint: turns about s_j through P_j, then
// about s_i through P_i
TreeJoint universal_tree_joint(const UniversalGeometry& g, const std::vector<Body>& bodies);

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
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  const UniversalGeometry& geometry() const { return g_; }
  // the joint coordinates (core/joint_coordinates.h): angle_j_deg about s_j, angle_i_deg about
  // s_i since the file's configuration, and their rates
  std::vector<std::string> output_names() const override { return universal_output_names(); }
  void outputs(const State& s, double* out) const override { universal_outputs(g_, Q0_, s, out); }

 private:
  UniversalGeometry g_;
  double c0_;  // s_i0·s_j0
  Mat3 Q0_;    // A_j0ᵀ A_i0 at the file's configuration
};

}  // namespace talus::core
