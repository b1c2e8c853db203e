#include "render/scene.h"

#include <algorithm>
#include <cmath>

#include "io/errors.h"
#include "io/io.h"

namespace talus::render {

Mat3 euler_to_A(const Vec4& p) {
  const double e0 = p[0];
  const Vec3 e = p.tail<3>();
  Mat3 et;
  et << 0, -e.z(), e.y(), e.z(), 0, -e.x(), -e.y(), e.x(), 0;
  return (e0 * e0 - e.dot(e)) * Mat3::Identity() + 2 * e * e.transpose() + 2 * e0 * et;
}

Mat3 link_frame(const Vec3& sj, const Vec3& si) {
  const Vec3 a = sj.normalized();
  const Vec3 b = (si - si.dot(a) * a).normalized();
  Mat3 F;
  F.col(0) = a;
  F.col(1) = b;
  F.col(2) = a.cross(b);
  return F;
}

int Model::body(const std::string& name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}
const ModelJoint* Model::joint(const std::string& name) const {
  for (const auto& j : joints)
    if (j.name == name) return &j;
  return nullptr;
}

namespace {

template <int N>
Eigen::Matrix<double, N, 1> vec(const nlohmann::json& j, const std::string& file, const std::string& where) {
  if (!j.is_array() || j.size() != N)
    throw ConfigError(file + ": " + where + ": expected an array of " + std::to_string(N) + " numbers, got " + j.dump());
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    if (!j[static_cast<size_t>(i)].is_number())
      throw ConfigError(file + ": " + where + "/" + std::to_string(i) + ": expected a number, got " + j[static_cast<size_t>(i)].dump());
    v[i] = j[static_cast<size_t>(i)].get<double>();
    if (!std::isfinite(v[i])) throw ConfigError(file + ": " + where + ": expected a finite number");
  }
  return v;
}

std::string str(const nlohmann::json& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string())
    throw ConfigError(file + ": " + where + "/" + key + ": expected a string, got " + (j.contains(key) ? j[key].dump() : "nothing"));
  return j[key].get<std::string>();
}

}  // namespace

Model parse_model(const nlohmann::json& j, const std::string& file) {
  Model m;
  if (!j.is_object() || !j.contains("bodies") || !j["bodies"].is_array())
    throw ConfigError(file + ": /bodies: expected an array of bodies");
  for (size_t k = 0; k < j["bodies"].size(); ++k) {
    const auto& b = j["bodies"][k];
    const std::string w = "/bodies/" + std::to_string(k);
    ModelBody body;
    body.name = str(b, "name", file, w);
    body.r0 = vec<3>(b.value("position_m", nlohmann::json()), file, w + "/position_m");
    body.p0 = vec<4>(b.value("euler_parameters", nlohmann::json()), file, w + "/euler_parameters").normalized();
    if (b.contains("mass_kg") && b["mass_kg"].is_number() && b.contains("inertia_kg_m2")) {
      body.mass = b["mass_kg"].get<double>();
      body.inertia = vec<3>(b["inertia_kg_m2"], file, w + "/inertia_kg_m2");
    }
    m.bodies.push_back(body);
  }
  if (j.contains("joints") && j["joints"].is_array()) {
    for (size_t k = 0; k < j["joints"].size(); ++k) {
      const auto& b = j["joints"][k];
      const std::string w = "/joints/" + std::to_string(k);
      ModelJoint jt;
      jt.name = str(b, "name", file, w);
      jt.type = b.value("type", "");
      jt.body_i = b.value("body_i", "");
      jt.body_j = b.value("body_j", "");
      auto opt = [&](const char* key) -> std::optional<Vec3> {
        if (!b.contains(key)) return std::nullopt;
        return vec<3>(b[key], file, w + "/" + key);
      };
      jt.point = opt("point_m");
      jt.point_i = opt("point_i_m");
      jt.point_j = opt("point_j_m");
      jt.axis_i = opt("axis_i");
      jt.axis_j = opt("axis_j");
      if (b.contains("link_length_m") && b["link_length_m"].is_number()) jt.link_length = b["link_length_m"].get<double>();
      m.joints.push_back(jt);
    }
  }
  if (j.contains("observe") && j["observe"].is_string()) m.observe = j["observe"].get<std::string>();
  return m;
}

Poses Poses::load(const std::filesystem::path& csv, const Model& model) {
  io::Table t = io::read_csv(csv);
  Poses p;
  const int ct = t.column("t");
  if (ct != 0) throw ConfigError(csv.string() + ":1: expected the first column to be t");
  for (const auto& b : model.bodies) {
    int c = t.column(b.name + ".x");
    static const char* names[] = {".x", ".y", ".z", ".e0", ".e1", ".e2", ".e3"};
    for (int k = 0; k < 7; ++k)
      if (c < 0 || t.column(b.name + names[k]) != c + k)
        throw ConfigError(csv.string() + ":1: expected columns " + b.name + ".x," + b.name + ".y,...," + b.name + ".e3 in order");
    p.body_col_.push_back(c);
  }
  // each joint's attachments (docs/LAYOUT.md "poses.csv"): points Pj, Pi and axes sj, si, as present
  for (const auto& j : model.joints) {
    std::array<int, 4> cols{-1, -1, -1, -1};
    static const char* att[] = {".Pj", ".Pi", ".sj", ".si"};
    for (int a = 0; a < 4; ++a) {
      const int c = t.column(j.name + att[a] + ".x");
      if (c < 0) continue;
      if (t.column(j.name + att[a] + ".y") != c + 1 || t.column(j.name + att[a] + ".z") != c + 2)
        throw ConfigError(csv.string() + ":1: expected columns " + j.name + att[a] + ".x,.y,.z in order");
      cols[static_cast<size_t>(a)] = c;
    }
    if (cols[0] < 0) continue;  // nothing to draw at
    if (cols[1] < 0 || (cols[2] < 0) != (cols[3] < 0))
      throw ConfigError(csv.string() + ":1: expected columns " + j.name + ".Pi.x..z (and both or neither of .sj, .si)");
    p.joint_col_[j.name] = cols;
  }
  if (t.rows.empty()) throw ConfigError(csv.string() + ": no rows");
  for (size_t i = 0; i < t.rows.size(); ++i) {
    if (i > 0 && !(t.rows[i][0] > t.rows[i - 1][0]))
      throw ConfigError(csv.string() + ":" + std::to_string(i + 2) + ": expected increasing t");
    p.t_.push_back(t.rows[i][0]);
  }
  p.rows_ = std::move(t.rows);
  return p;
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
  auto v3 = [&](int c) {
    const auto u = static_cast<size_t>(c);
    return Vec3((1 - w) * a[u] + w * b[u], (1 - w) * a[u + 1] + w * b[u + 1], (1 - w) * a[u + 2] + w * b[u + 2]);
  };
  Pose p;
  p.t = t;
  for (int c : body_col_) {
    const auto u = static_cast<size_t>(c);
    Vec4 qa(a[u + 3], a[u + 4], a[u + 5], a[u + 6]), qb(b[u + 3], b[u + 4], b[u + 5], b[u + 6]);
    if (qa.dot(qb) < 0) qb = -qb;  // same rotation, nearer sign
    p.bodies.push_back({v3(c), ((1 - w) * qa + w * qb).normalized()});
  }
  for (const auto& [name, c] : joint_col_) {
    if (c[2] >= 0) p.joints[name] = {v3(c[0]), v3(c[1]), v3(c[2]).normalized(), v3(c[3]).normalized(), true};
    else p.joints[name] = {v3(c[0]), v3(c[1]), Vec3::Zero(), Vec3::Zero(), false};
  }
  return p;
}

std::vector<Vec3> Poses::body_track(int body) const {
  std::vector<Vec3> out;
  const auto c = static_cast<size_t>(body_col_.at(static_cast<size_t>(body)));
  for (const auto& r : rows_) out.emplace_back(r[c], r[c + 1], r[c + 2]);
  return out;
}

Placement load_placement(const std::filesystem::path& file) {
  const nlohmann::json j = io::JsonDoc::load(file).root();
  const std::string f = file.string();
  Placement pl;
  if (!j.is_object()) throw ConfigError(f + ": /: expected an object");
  for (const auto& [k, v] : j.items())
    if (k != "rotation" && k != "meshes" && k != "comment")
      throw ConfigError(f + ": /" + k + ": unknown key (expected rotation, meshes, comment)");
  if (j.contains("rotation")) {
    const auto& r = j["rotation"];
    if (!r.is_array() || r.size() != 3) throw ConfigError(f + ": /rotation: expected 3 rows of 3 numbers");
    for (int i = 0; i < 3; ++i) pl.rotation.row(i) = vec<3>(r[static_cast<size_t>(i)], f, "/rotation/" + std::to_string(i)).transpose();
    if ((pl.rotation * pl.rotation.transpose() - Mat3::Identity()).norm() > 1e-9 || pl.rotation.determinant() < 0)
      throw ConfigError(f + ": /rotation: expected a proper rotation matrix");
  }
  if (!j.contains("meshes") || !j["meshes"].is_array() || j["meshes"].empty())
    throw ConfigError(f + ": /meshes: expected a non-empty array");
  for (size_t k = 0; k < j["meshes"].size(); ++k) {
    const auto& m = j["meshes"][k];
    const std::string w = "/meshes/" + std::to_string(k);
    if (!m.is_object()) throw ConfigError(f + ": " + w + ": expected an object");
    for (const auto& [key, v] : m.items())
      if (key != "name" && key != "file" && key != "follows" && key != "anchor" && key != "offset_m" && key != "scale" && key != "colour" && key != "comment")
        throw ConfigError(f + ": " + w + "/" + key + ": unknown key");
    MeshPlacement mp;
    mp.name = str(m, "name", f, w);
    mp.file = file.parent_path() / str(m, "file", f, w);
    mp.follows = str(m, "follows", f, w);
    if (mp.follows.rfind("body:", 0) != 0 && mp.follows.rfind("link:", 0) != 0)
      throw ConfigError(f + ": " + w + "/follows: expected \"body:<name>\" or \"link:<joint>\", got \"" + mp.follows + "\"");
    if (m.contains("anchor") && m["anchor"].is_array()) {
      mp.anchor = "origin";
      mp.anchor_m = vec<3>(m["anchor"], f, w + "/anchor");
    } else {
      mp.anchor = m.contains("anchor") ? str(m, "anchor", f, w) : "origin";
    }
    if (m.contains("offset_m")) mp.offset_m = vec<3>(m["offset_m"], f, w + "/offset_m");
    if (m.contains("scale")) {
      if (m["scale"].is_number()) mp.scale = Vec3::Constant(m["scale"].get<double>());
      else mp.scale = vec<3>(m["scale"], f, w + "/scale");
      if ((mp.scale.array() <= 0).any()) throw ConfigError(f + ": " + w + "/scale: expected positive factors");
    }
    if (m.contains("colour")) {
      const Vec3 c = vec<3>(m["colour"], f, w + "/colour");
      mp.colour = Vec4(c.x(), c.y(), c.z(), 1.0);
    }
    pl.meshes.push_back(mp);
  }
  return pl;
}

Mat4 initial_mesh_transform(const Placement& pl, const MeshPlacement& m, const Model& model, const std::string& model_file) {
  Vec3 anchor = m.anchor_m;
  if (m.anchor.rfind("body:", 0) == 0) {
    const int b = model.body(m.anchor.substr(5));
    if (b < 0) throw ConfigError(model_file + ": /bodies: the mesh " + m.name + " is anchored to body " + m.anchor.substr(5) + ", which the model lacks");
    anchor = model.bodies[static_cast<size_t>(b)].r0;
  } else if (m.anchor.rfind("joint:", 0) == 0) {
    std::string name = m.anchor.substr(6);
    const bool point_i = name.size() > 2 && name.compare(name.size() - 2, 2, ".i") == 0;
    if (point_i) name.resize(name.size() - 2);
    const ModelJoint* j = model.joint(name);
    if (!j) throw ConfigError(model_file + ": /joints: the mesh " + m.name + " is anchored to joint " + name + ", which the model lacks");
    const auto& p = point_i ? j->point_i : (j->point ? j->point : j->point_j);
    if (!p) throw ConfigError(model_file + ": /joints: joint " + name + " has no point for the mesh " + m.name);
    anchor = *p;
  } else if (m.anchor != "origin") {
    throw ConfigError("placement: mesh " + m.name + ": anchor: expected origin, body:<name>, joint:<name>[.i] or [x,y,z], got " + m.anchor);
  }
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = m.scale.asDiagonal() * pl.rotation;
  T.topRightCorner<3, 1>() = anchor + m.offset_m;
  return T;
}

Mat4 follow_transform(const std::string& follows, const Model& model, const Pose& pose0, const Pose& pose) {
  Mat4 G = Mat4::Identity();
  if (follows.rfind("body:", 0) == 0) {
    const int b = model.body(follows.substr(5));
    if (b < 0) throw ConfigError("model: no body " + follows.substr(5) + " for a mesh that follows it");
    const auto& q0 = pose0.bodies[static_cast<size_t>(b)];
    const auto& q = pose.bodies[static_cast<size_t>(b)];
    // p = r + A s',  s' = A0ᵀ (p0 - r0)
    const Mat3 R = euler_to_A(q.p) * euler_to_A(q0.p).transpose();
    G.topLeftCorner<3, 3>() = R;
    G.topRightCorner<3, 1>() = q.r - R * q0.r;
  } else {
    const std::string name = follows.substr(5);
    const auto it0 = pose0.joints.find(name);
    const auto it = pose.joints.find(name);
    if (it0 == pose0.joints.end() || it == pose.joints.end())
      throw ConfigError("poses.csv: no columns " + name + ".Pj.x.. for the link that a mesh follows");
    // R(t) = F(t) F(0)ᵀ, translating with Pj
    const Mat3 R = link_frame(it->second.sj, it->second.si) * link_frame(it0->second.sj, it0->second.si).transpose();
    G.topLeftCorner<3, 3>() = R;
    G.topRightCorner<3, 1>() = it->second.Pj - R * it0->second.Pj;
  }
  return G;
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
  const Camera dir = named_camera(name);
  Camera c;
  c.fov_y_deg = dir.fov_y_deg;
  c.up = dir.up;
  const Vec3 back = (dir.eye - dir.target).normalized();  // from the target towards the eye
  const Vec3 s = (-back).cross(c.up).normalized(), u = s.cross(-back);
  // centre the box's projection, then the nearest distance at which all 8 corners are inside the
  // view with a margin: a corner p (from the target) at depth d - p·back needs
  // |p·s| ≤ tan(h_x)(d - p·back) and |p·u| ≤ tan(h_y)(d - p·back)
  Vec3 centre = 0.5 * (lo + hi);
  double smin = 1e300, smax = -1e300, umin = 1e300, umax = -1e300;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p = Vec3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()) - centre;
    smin = std::min(smin, p.dot(s)); smax = std::max(smax, p.dot(s));
    umin = std::min(umin, p.dot(u)); umax = std::max(umax, p.dot(u));
  }
  centre += 0.5 * (smin + smax) * s + 0.5 * (umin + umax) * u;
  const double ty = std::tan(c.fov_y_deg * M_PI / 360.0), tx = ty * aspect, margin = 1.08;
  double d = 1e-3;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p = Vec3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()) - centre;
    d = std::max({d, margin * std::abs(p.dot(s)) / tx + p.dot(back), margin * std::abs(p.dot(u)) / ty + p.dot(back)});
  }
  c.target = centre;
  c.eye = centre + d * back;
  return c;
}

Camera named_camera(const std::string& name) {
  const Vec3 target(0.07, 0.0, 0.15);  // the knee (z 0.50) to the lowest toes of a plantarflexed foot (z -0.15)
  const double d = 1.45;
  if (name == "sagittal") return {target + Vec3(0, -d, 0), target, Vec3::UnitZ()};        // from the lateral side (-y)
  if (name == "frontal") return {target + Vec3(d, 0, 0), target, Vec3::UnitZ()};          // from the front, looking toward -x
  if (name == "transverse") return {Vec3(0.09, 0, 1.05), Vec3(0.09, 0, 0), Vec3::UnitX()};  // from above, anterior up
  if (name == "oblique") return {target + d * Vec3(0.62, -0.68, 0.38).normalized(), target, Vec3::UnitZ()};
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
