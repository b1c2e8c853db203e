#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/errors.h"
#include "io/io.h"
#include "io/joint_frame.h"

namespace talus::render {

Mat3 euler_to_A(const Vec4& p) {
  const double e0 = p[0];
  const Vec3 e = p.tail<3>();
  Mat3 et;
  et << 0, -e.z(), e.y(), e.z(), 0, -e.x(), -e.y(), e.x(), 0;
  return (e0 * e0 - e.dot(e)) * Mat3::Identity() + 2 * e * e.transpose() + 2 * e0 * et;
}

Poses::Poses(io::run_folder::PosesTable table, const Model& model) {
  body_col_ = std::move(table.body_col);
  att_col_ = std::move(table.attachment_col);
  for (const auto& j : model.joints) {
    std::vector<bool> axis;
    for (const auto& a : j.attachments) axis.push_back(a.axis);
    att_axis_.push_back(axis);
  }
  for (const auto& r : table.table.rows) t_.push_back(r[0]);
  rows_ = std::move(table.table.rows);
}

Pose Poses::at(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  size_t hi = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
  hi = std::clamp<size_t>(hi, 1, std::max<size_t>(t_.size() - 1, 1));
  const size_t lo = t_.size() > 1 ? hi - 1 : 0;
  if (t_.size() == 1) hi = 0;
  const double w = hi == lo ? 0.0 : (t - t_[lo]) / (t_[hi] - t_[lo]);
  const auto& a = rows_[lo];
  const auto& b = rows_[hi];
  auto v3c = [&](int c) {
    const auto u = static_cast<size_t>(c);
    return Vec3((1 - w) * a[u] + w * b[u], (1 - w) * a[u + 1] + w * b[u + 1], (1 - w) * a[u + 2] + w * b[u + 2]);
  };
  Pose p;
  p.t = t;
  for (int c : body_col_) {
    const auto u = static_cast<size_t>(c);
    Vec4 qa(a[u + 3], a[u + 4], a[u + 5], a[u + 6]), qb(b[u + 3], b[u + 4], b[u + 5], b[u + 6]);
    if (qa.dot(qb) < 0) qb = -qb;  // same rotation, nearer sign
    p.bodies.push_back({v3c(c), ((1 - w) * qa + w * qb).normalized()});
  }
  for (size_t j = 0; j < att_col_.size(); ++j) {
    std::vector<Vec3> att;
    for (size_t k = 0; k < att_col_[j].size(); ++k) {
      const Vec3 x = v3c(att_col_[j][k]);
      att.push_back(att_axis_[j][k] ? Vec3(x.normalized()) : x);
    }
    p.attachments.push_back(att);
  }
  return p;
}

std::vector<Vec3> Poses::body_track(int body) const {
  std::vector<Vec3> out;
  const auto c = static_cast<size_t>(body_col_.at(static_cast<size_t>(body)));
  for (const auto& r : rows_) out.emplace_back(r[c], r[c + 1], r[c + 2]);
  return out;
}

Mat4 visual_local(const Visual& v) {
  Mat3 R;
  for (int i = 0; i < 3; ++i) R.row(i) = v3(v.rotation[static_cast<size_t>(i)]).transpose();
  Vec3 scale = v3(v.scale);
  if (v.shape == "box") scale = 0.5 * v3(v.size);  // the cube [-1, 1]³
  else if (!v.shape.empty()) scale = v3(v.size);   // unit sphere; cylinder of radius 1, z 0..1
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = R * scale.asDiagonal();
  M.topRightCorner<3, 1>() = v3(v.position);
  if (v.shape == "cylinder" || v.shape == "capsule") M.topRightCorner<3, 1>() -= 0.5 * v.size[2] * R.col(2);  // centred on its position
  return M;
}

std::optional<Mat4> joint_frame(const io::run_folder::ModelJoint& j, const std::vector<Vec3>& att) {
  std::vector<std::pair<bool, Vec3>> global;
  for (size_t k = 0; k < j.attachments.size() && k < att.size(); ++k) global.emplace_back(j.attachments[k].axis, att[k]);
  const std::optional<io::JointFrame> F = io::joint_frame(global);
  if (!F) return std::nullopt;
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = F->axes;
  M.topRightCorner<3, 1>() = F->origin;
  return M;
}

Mat4 body_frame(const BodyPose& b) {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = euler_to_A(b.p);
  M.topRightCorner<3, 1>() = b.r;
  return M;
}

const std::array<const char*, 4> kCameraNames = {"sagittal", "frontal", "transverse", "oblique"};

Vec3 equal_inertia_ellipsoid(double mass, const Vec3& I) {
  if (!(mass > 0)) return Vec3::Constant(0.01);
  Vec3 a;
  for (int k = 0; k < 3; ++k) {
    const double s = 2.5 * (I.sum() - 2 * I(k)) / mass;
    a(k) = std::sqrt(std::max(s, 0.0));
  }
  const double floor = 0.01 * std::max(a.maxCoeff(), 1e-6);
  return a.cwiseMax(floor);
}


Camera framing_camera(const std::string& name, const Vec3& lo, const Vec3& hi, double aspect) {
  const auto [back, up] = view_direction(name);
  return framing_camera(back, up, 30.0, lo, hi, aspect);
}

Camera framing_camera(const Vec3& back, const Vec3& up, double fov_y_deg, const Vec3& lo, const Vec3& hi, double aspect) {
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k) corners.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  return framing_camera(back, up, fov_y_deg, corners, aspect);
}

Camera framing_camera(const Vec3& back_in, const Vec3& up, double fov_y_deg, const std::vector<Vec3>& points, double aspect) {
  Camera c;
  c.fov_y_deg = fov_y_deg;
  c.up = up;
  const Vec3 back = back_in.normalized();  // from the target towards the eye
  const Vec3 s = (-back).cross(c.up).normalized(), u = s.cross(-back);
  if (points.empty()) {
    c.target = Vec3::Zero();
    c.eye = back;
    return c;
  }
  // centre the points' projection, then the nearest distance at which all are inside the view with
  // a margin: a point p (from the target) at depth d - p·back needs |p·s| ≤ tan(h_x)(d - p·back)
  // and |p·u| ≤ tan(h_y)(d - p·back)
  Vec3 centre = Vec3::Zero();
  for (const auto& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  double smin = 1e300, smax = -1e300, umin = 1e300, umax = -1e300;
  for (const auto& q : points) {
    const Vec3 p = q - centre;
    smin = std::min(smin, p.dot(s)); smax = std::max(smax, p.dot(s));
    umin = std::min(umin, p.dot(u)); umax = std::max(umax, p.dot(u));
  }
  centre += 0.5 * (smin + smax) * s + 0.5 * (umin + umax) * u;
  const double ty = std::tan(c.fov_y_deg * M_PI / 360.0), tx = ty * aspect, margin = 1.08;
  double d = 1e-3;
  for (const auto& q : points) {
    const Vec3 p = q - centre;
    d = std::max({d, margin * std::abs(p.dot(s)) / tx + p.dot(back), margin * std::abs(p.dot(u)) / ty + p.dot(back)});
  }
  c.target = centre;
  c.eye = centre + d * back;
  return c;
}

std::pair<Vec3, Vec3> view_direction(const std::string& name) {
  if (name == "sagittal") return {Vec3(0, -1, 0), Vec3::UnitZ()};   // from the -y side
  if (name == "frontal") return {Vec3(1, 0, 0), Vec3::UnitZ()};     // from +x, looking toward -x
  if (name == "transverse") return {Vec3(0, 0, 1), Vec3::UnitX()};  // from above, +x up
  if (name == "oblique") return {Vec3(0.62, -0.68, 0.38).normalized(), Vec3::UnitZ()};
  throw ConfigError("camera: expected one of sagittal, frontal, transverse, oblique, got \"" + name + "\"");
}

Mat4 view_matrix(const Camera& c) {
  const Vec3 f = (c.target - c.eye).normalized();
  const Vec3 s = f.cross(c.up).normalized();
  const Vec3 u = s.cross(f);
  Mat4 V = Mat4::Identity();
  V.row(0) << s.x(), s.y(), s.z(), -s.dot(c.eye);
  V.row(1) << u.x(), u.y(), u.z(), -u.dot(c.eye);
  V.row(2) << -f.x(), -f.y(), -f.z(), f.dot(c.eye);
  return V;
}

Mat4 projection_matrix(const Camera& c, double aspect) {
  const double dist = (c.target - c.eye).norm();
  const double n = 0.05, fa = std::max(10.0, 4.0 * dist);
  const double t = 1.0 / std::tan(c.fov_y_deg * M_PI / 360.0);
  Mat4 P = Mat4::Zero();
  P(0, 0) = t / aspect;
  P(1, 1) = t;
  P(2, 2) = (fa + n) / (n - fa);
  P(2, 3) = 2 * fa * n / (n - fa);
  P(3, 2) = -1;
  return P;
}

double pixels_per_metre(const Camera& c, int height) {
  const double d = (c.target - c.eye).norm();
  return static_cast<double>(height) / (2.0 * d * std::tan(c.fov_y_deg * M_PI / 360.0));
}

double scale_bar_m(double px_per_m, double max_px) {
  const double most = max_px / px_per_m, p10 = std::pow(10.0, std::floor(std::log10(most)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p10 <= most * (1 + 1e-12)) return m * p10;
  return p10;
}

std::string length_label(double m) {
  char buf[64];
  if (m >= 1) std::snprintf(buf, sizeof buf, "%g m", m);
  else if (m >= 0.01 - 1e-15) std::snprintf(buf, sizeof buf, "%g cm", std::round(m * 1e4) / 100);
  else std::snprintf(buf, sizeof buf, "%g mm", std::round(m * 1e6) / 1000);
  return buf;
}

Vec4 force_colour(double fraction) {
  const double u = std::isnan(fraction) ? 0.0 : std::clamp(fraction, 0.0, 1.0);
  const Vec3 low(0.0, 64.0 / 255.0, 1.0), high(1.0, 0.0, 0.0);
  Vec4 c;
  c << (1 - u) * low + u * high, 1.0;
  return c;
}

Mat4 cylinder_between(const Vec3& a, const Vec3& b, double radius) {
  const Vec3 d = b - a;
  const double len = d.norm();
  const Vec3 z = len > 0 ? Vec3(d / len) : Vec3::UnitZ();
  const Vec3 x = (std::fabs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(z).normalized();
  const Vec3 y = z.cross(x);
  Mat4 M = Mat4::Identity();
  M.block<3, 1>(0, 0) = radius * x;
  M.block<3, 1>(0, 1) = radius * y;
  M.block<3, 1>(0, 2) = len * z;
  M.block<3, 1>(0, 3) = a;
  return M;
}

Mat4 sphere_at(const Vec3& c, double radius) {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() *= radius;
  M.topRightCorner<3, 1>() = c;
  return M;
}

}  // namespace talus::render
