#include "core/ground_fixed.h"

namespace talus::core {

namespace {
// (body axis index, ground axis index) of the three orientation rows
constexpr int kAxisPairs[3][2] = {{1, 2}, {2, 0}, {0, 1}};
}  // namespace

GroundFixed::GroundFixed(int body, const Body& b) : k_(body), r0_(b.r0), A0_(rotation_from_euler(b.p0)) {}

void GroundFixed::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState& b = s[k_];
  out.head<3>() = b.r - r0_;
  for (int row = 0; row < 3; ++row)
    out(3 + row) = b.A.col(kAxisPairs[row][0]).dot(A0_.col(kAxisPairs[row][1]));
}

void GroundFixed::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  const BodyState& b = s[k_];
  out.block<3, 3>(0, col_r(k_)) = Mat3::Identity();
  for (int row = 0; row < 3; ++row) {
    // d/dt (a·c0) = (ω × a)·c0 = ω·(a × c0)
    const Vec3 a = b.A.col(kAxisPairs[row][0]);
    const Vec3 c0 = A0_.col(kAxisPairs[row][1]);
    out.block<1, 3>(3 + row, col_w(k_)) = a.cross(c0).transpose();
  }
}

void GroundFixed::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState& b = s[k_];
  out.head<3>().setZero();
  for (int row = 0; row < 3; ++row) {
    // Φ̈ = (ω̇ × a + ω × ȧ)·c0, so γ = -(ω × ȧ)·c0
    const Vec3 a = b.A.col(kAxisPairs[row][0]);
    const Vec3 ad = b.w.cross(a);
    out(3 + row) = -b.w.cross(ad).dot(A0_.col(kAxisPairs[row][1]));
  }
}

std::vector<int> GroundFixed::bodies() const { return {k_}; }

std::vector<Constraint::Attachment> GroundFixed::attachments() const { return {}; }

Eigen::MatrixXd GroundFixed::allowed_motions(const State&, int nv) const { return Eigen::MatrixXd::Zero(nv, 0); }

}  // namespace talus::core

namespace talus::core {
std::optional<TreeJoint> GroundFixed::tree_joint(const std::vector<Body>&) const { return TreeJoint{-1, k_, {}}; }
}  // namespace talus::core
