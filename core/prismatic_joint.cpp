#include "core/prismatic_joint.h"

namespace talus::core {

AxisLine::AxisLine(int i_, const Body& bi, int j_, const Body& bj, const Vec3& P, const Vec3& axis)
    : i(i_), j(j_), sPi(local_point(bi, P)), sPj(local_point(bj, P)), si(local_vector(bi, axis)) {
  Vec3 u, w;
  perpendicular_pair(axis, u, w);
  ui = local_vector(bi, u);
  uj = local_vector(bj, u);
  wj = local_vector(bj, w);
}

void AxisLine::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState &bi = s[i], &bj = s[j];
  const Vec3 d = bi.point(sPi) - bj.point(sPj), a = bi.A * si, u = bj.A * uj, w = bj.A * wj;
  out << a.dot(u), a.dot(w), d.dot(u), d.dot(w);
}

void AxisLine::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  const BodyState &bi = s[i], &bj = s[j];
  const MovingVector a(bi, si), u(bj, uj), w(bj, wj);
  dot_jacobian(i, a, j, u, out, 0);
  dot_jacobian(i, a, j, w, out, 1);
  const Vec3 Si = bi.A * sPi, Sj = bj.A * sPj, d = bi.r + Si - bj.r - Sj;
  point_dot_jacobian(i, Si, j, Sj, u.a, d, out, 2);
  point_dot_jacobian(i, Si, j, Sj, w.a, d, out, 3);
}

void AxisLine::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  const BodyState &bi = s[i], &bj = s[j];
  const MovingVector a(bi, si), u(bj, uj), w(bj, wj), Si(bi, sPi), Sj(bj, sPj);
  out << dot_gamma(bi, a, bj, u), dot_gamma(bi, a, bj, w), point_dot_gamma(bi, Si, bj, Sj, u),
      point_dot_gamma(bi, Si, bj, Sj, w);
}

std::vector<Constraint::Attachment> AxisLine::attachments() const {
  return {{"Pj", j, sPj, false}, {"Pi", i, sPi, false}, {"sj", j, uj.cross(wj), true}, {"si", i, si, true}};
}

void PrismaticJoint::phi(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  l_.phi(s, out.head<4>());
  out(4) = (s[l_.i].A * l_.ui).dot(s[l_.j].A * l_.wj);
}

void PrismaticJoint::jacobian(const State& s, Eigen::Ref<Eigen::MatrixXd> out) const {
  l_.jacobian(s, out.topRows<4>());
  dot_jacobian(l_.i, MovingVector(s[l_.i], l_.ui), l_.j, MovingVector(s[l_.j], l_.wj), out, 4);
}

void PrismaticJoint::gamma(const State& s, Eigen::Ref<Eigen::VectorXd> out) const {
  l_.gamma(s, out.head<4>());
  out(4) = dot_gamma(s[l_.i], MovingVector(s[l_.i], l_.ui), s[l_.j], MovingVector(s[l_.j], l_.wj));
}

Eigen::MatrixXd PrismaticJoint::allowed_motions(const State& s, int nv) const {
  // body i translates along the axis (body j at rest)
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(nv, 1);
  m.block<3, 1>(col_r(l_.i), 0) = s[l_.j].A * l_.uj.cross(l_.wj);
  return m;
}

double AxisLine::translation(const State& s) const {
  const Vec3 d = s[i].point(sPi) - s[j].point(sPj);
  return d.dot(s[j].A * uj.cross(wj));
}

double AxisLine::translation_rate(const State& s) const {
  const BodyState &bi = s[i], &bj = s[j];
  const Vec3 d = bi.point(sPi) - bj.point(sPj), axis = bj.A * uj.cross(wj);
  const Vec3 dd = bi.rd + bi.w.cross(bi.A * sPi) - bj.rd - bj.w.cross(bj.A * sPj);
  return dd.dot(axis) + d.dot(bj.w.cross(axis));
}

void PrismaticJoint::outputs(const State& s, double* out) const {
  out[0] = l_.translation(s);
  out[1] = l_.translation_rate(s);
}

}  // namespace talus::core

namespace talus::core {
// a slide along the axis (fixed in body j)
std::optional<TreeJoint> PrismaticJoint::tree_joint(const std::vector<Body>& b) const {
  const Body& bj = b[static_cast<size_t>(l_.j)];
  return TreeJoint{l_.j, l_.i, {Screw{initial_vector(bj, l_.uj.cross(l_.wj)), initial_point(bj, l_.sPj), true}}};
}
}  // namespace talus::core
