#include "core/universal_joint.h"

#include <numbers>

#include "core/joint_coordinates.h"

namespace talus::core {

UniversalJoint::UniversalJoint(int i, const Body& bi, int j, const Body& bj, const Vec3& P, const Vec3& s_i,
                               const Vec3& s_j)
    : g_{i, j, local_point(bi, P), local_point(bj, P), local_vector(bi, s_i), local_vector(bj, s_j)},
      c0_(s_i.dot(s_j)), Q0_(initial_relative_rotation(bi, bj)) {}

// (the modified joint's classical equations: it reports its coordinates itself)
UniversalJoint::UniversalJoint(const UniversalGeometry& g, double c0) : g_(g), c0_(c0), Q0_(Mat3::Identity()) {}

Mat3 initial_relative_rotation(const Body& bi, const Body& bj) {
  return rotation_from_euler(bj.p0).transpose() * rotation_from_euler(bi.p0);
}

std::vector<std::string> universal_output_names() { return {"angle_j_deg", "angle_i_deg", "rate_j_deg_s", "rate_i_deg_s"}; }

void universal_outputs(const UniversalGeometry& g, const Mat3& Q0, const State& s, double* out) {
  const BodyState &bi = s[g.i], &bj = s[g.j];
  const double deg = 180.0 / std::numbers::pi;
  // in body j's coordinates: s_j, and s_i where the file puts it
  const Vec3 si0 = Q0 * g.si;
  const Eigen::Vector2d q = two_axis_angles(relative_rotation(bi, bj, Q0), g.sj, si0);
  out[0] = q[0] * deg;
  out[1] = q[1] * deg;
  // ω_i - ω_j = q̇_j s_j + q̇_i s_i (global)
  Eigen::Matrix<double, 3, 2> axes;
  axes.col(0) = bj.A * g.sj;
  axes.col(1) = bi.A * g.si;
  const Eigen::Vector2d rates = axes.colPivHouseholderQr().solve(bi.w - bj.w);
  out[2] = rates[0] * deg;
  out[3] = rates[1] * deg;
}

void UniversalJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState &bi = s[g_.i], &bj = s[g_.j];
  out.head<3>() = bj.point(g_.sPj) - bi.point(g_.sPi);              // Eq. 10, first row
  out(3) = (bi.A * g_.si).dot(bj.A * g_.sj) - c0_;                   // Eq. 9
}

void UniversalJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  const BodyState &bi = s[g_.i], &bj = s[g_.j];
  point_jacobian(g_.i, bi.A * g_.sPi, g_.j, bj.A * g_.sPj, out.topRows<3>());  // Eq. 15
  dot_jacobian(g_.i, MovingVector(bi, g_.si), g_.j, MovingVector(bj, g_.sj), out, 3);
}

void UniversalJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState &bi = s[g_.i], &bj = s[g_.j];
  out.head<3>() = point_gamma(bi, MovingVector(bi, g_.sPi), bj, MovingVector(bj, g_.sPj));  // Eq. 19
  out(3) = dot_gamma(bi, MovingVector(bi, g_.si), bj, MovingVector(bj, g_.sj));
}

std::vector<int> UniversalJoint::bodies() const { return {g_.i, g_.j}; }

std::vector<Constraint::Attachment> UniversalJoint::attachments() const { return universal_attachments(g_); }

Eigen::MatrixXd UniversalJoint::allowed_motions(const State& s, int nv) const {
  // body i turns about s_j and about s_i, both through P (body j at rest)
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 2);
  const Vec3 P = s[g_.j].point(g_.sPj);
  rotation_motion(s, g_.i, s[g_.j].A * g_.sj, P, m.col(0));
  rotation_motion(s, g_.i, s[g_.i].A * g_.si, P, m.col(1));
  return m;
}

std::vector<Constraint::Attachment> universal_attachments(const UniversalGeometry& g) {
  return {{"Pj", g.j, g.sPj, false}, {"Pi", g.i, g.sPi, false}, {"sj", g.j, g.sj, true}, {"si", g.i, g.si, true}};
}

}  // namespace talus::core

namespace talus::core {
// a turn about s_j (fixed in body j) through P_j, then about s_i (fixed in body i) through P_i: the
// joint's coordinates (core/joint_coordinates.h) counted from the initial configuration
TreeJoint universal_tree_joint(const UniversalGeometry& g, const std::vector<Body>& b) {
  const Body &bi = b[static_cast<size_t>(g.i)], &bj = b[static_cast<size_t>(g.j)];
  return TreeJoint{g.j, g.i, {Screw{initial_vector(bj, g.sj), initial_point(bj, g.sPj), false},
                              Screw{initial_vector(bi, g.si), initial_point(bi, g.sPi), false}}};
}
std::optional<TreeJoint> UniversalJoint::tree_joint(const std::vector<Body>& b) const { return universal_tree_joint(g_, b); }
}  // namespace talus::core
