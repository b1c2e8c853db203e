// Modified universal joint (the paper's Sect. 3 with the corrections of docs/equations.md, "Universal joints"): a massless link
// of length l joins P_j on body j (talocrural) to P_i on body i (talocalcaneal); s_j and s_i
// keep their angle and their angles to the link vector d = r_j + s_j^P - r_i - s_i^P.
//   Φ = { dᵀd - l² ; s_i·s_j - s_i0·s_j0 ; s_i·d - s_i0·d0 ; s_j·d - s_j0·d0 }   (4 equations)
// Row 1 is used divided by 2l, (dᵀd - l²)/2l: the same equation, with a gradient of unit size at
// any l, so the constraint matrix stays well conditioned as l → 0 (unscaled, its gradient 2dᵀ
// shrinks with l and a 10-µm link is refused as near singular).
// With l = 0 the link vanishes and these rows degenerate (d = 0 makes rows 1, 3, 4 vanish with
// their gradients), so the joint switches to the classical equations of UniversalJoint.
#pragma once
#include <optional>

#include "core/universal_joint.h"

namespace talus::core {

class ModifiedUniversalJoint final : public Constraint {
 public:
  // below this length (m) the classical formulation is used
  static constexpr double kMinLinkLength = 1e-12;

  // P_j, P_i, s_i, s_j in global coordinates at the initial configuration; l = |P_j - P_i|
  ModifiedUniversalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P_j, const Vec3& P_i,
                         const Vec3& s_i, const Vec3& s_j);
  std::string_view type() const override { return classical_ ? "modified_universal(l=0: classical)" : "modified_universal"; }
  int rows() const override { return 4; }
  void phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  void jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const override;
  void gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const override;
  std::vector<int> bodies() const override;
  std::vector<Attachment> attachments() const override;
  std::optional<TreeJoint> tree_joint(const std::vector<Body>& bodies) const override;
  Eigen::MatrixXd allowed_motions(const State& s, int nv) const override;
  const UniversalGeometry& geometry() const { return g_; }
  double link_length() const { return l_; }
  bool uses_classical() const { return classical_.has_value(); }
  // the joint coordinates: rotations about s_j, then s_i (the link turns with s_j)
  std::vector<std::string> output_names() const override { return universal_output_names(); }
  void outputs(const State& s, double* out) const override { universal_outputs(g_, Q0_, s, out); }

 private:
  UniversalGeometry g_;
  double l_;
  double c_ij_, c_id_, c_jd_;  // s_i0·s_j0, s_i0·d0, s_j0·d0
  std::optional<UniversalJoint> classical_;
  Mat3 Q0_;  // A_j0ᵀ A_i0 at the file's configuration
};

}  // namespace talus::core
