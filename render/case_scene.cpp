#include "render/case_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/errors.h"
#include "io/io.h"
#include "io/run_folder.h"

namespace talus::render {

namespace rf = io::run_folder;

const MeshCache::Entry& MeshCache::get(const std::string& file) {
  auto it = entries_.find(file);
  if (it != entries_.end()) return it->second;
  const Mesh m = load_mesh(file);
  Entry e;
  e.id = r_.add_mesh(m);
  e.lo = Vec3(m.lo[0], m.lo[1], m.lo[2]);
  e.hi = Vec3(m.hi[0], m.hi[1], m.hi[2]);
  e.positions = std::make_shared<const std::vector<float>>(m.positions);
  return entries_.emplace(file, e).first->second;
}

namespace {

// the markers' colours (the legend names them)
const Vec4 kFirstBody(0.95, 0.55, 0.10, 1), kOtherBody(0.55, 0.25, 0.80, 1), kLink(0.25, 0.25, 0.28, 1), kCom(0.10, 0.10, 0.10, 1),
    kTrail(0.85, 0.1, 0.1, 1), kNoSeries(0.5, 0.5, 0.5, 1);

const Vec3 kPalette[] = {{0.35, 0.55, 0.85}, {0.85, 0.55, 0.30}, {0.45, 0.75, 0.45}, {0.75, 0.45, 0.70}, {0.80, 0.75, 0.35}};

void grow(std::pair<Vec3, Vec3>& b, const Mat4& M, const Vec3& lo, const Vec3& hi) {
  for (int k = 0; k < 8; ++k) {
    const Vec3 c(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    const Vec3 p = M.topLeftCorner<3, 3>() * c + M.topRightCorner<3, 1>();
    b.first = b.first.cwiseMin(p);
    b.second = b.second.cwiseMax(p);
  }
}

std::string fmt(const char* f, double a, double b = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

std::string time_label(double t) {
  std::string s = fmt("%.3f", t);
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s;
}

std::vector<OwnedVisual> drawn_visuals(const Model& model) {
  std::vector<OwnedVisual> out;
  // every visual, a body without any drawn as its solid ellipsoid of equal inertia
  for (size_t k = 0; k < model.bodies.size(); ++k) {
    const auto& b = model.bodies[k];
    std::vector<Visual> vs = b.visuals;
    if (vs.empty()) {
      Visual e;
      e.shape = "ellipsoid";
      const Vec3 a = equal_inertia_ellipsoid(b.mass, v3(b.inertia));
      e.size = {a.x(), a.y(), a.z()};
      const Vec3& c = kPalette[k % 5];
      e.colour = {c.x(), c.y(), c.z()};
      vs.push_back(e);
    }
    for (auto& v : vs) out.push_back({static_cast<int>(k), std::move(v)});
  }
  for (size_t j = 0; j < model.joints.size(); ++j)
    for (const auto& v : model.joints[j].visuals) out.push_back({-static_cast<int>(j) - 1, v});
  return out;
}

CaseScene::CaseScene(MeshCache& meshes, const std::filesystem::path& run_dir, const std::string& case_dir, std::string label,
                     const RenderSettings& settings)
    : label_(std::move(label)), floor_(settings.floor), legend_(settings.legend), scale_bar_(settings.scale_bar), triad_(settings.triad) {
  model_ = rf::read_case_model(run_dir, case_dir);
  poses_ = Poses(rf::read_poses(run_dir, case_dir, model_), model_);
  for (auto& v : drawn_visuals(model_)) {
    Item it;
    it.owner = v.owner;
    it.visual = std::move(v.visual);
    items_.push_back(std::move(it));
  }
  for (auto& it : items_) {
    it.local = visual_local(it.visual);
    it.colour = Vec4(it.visual.colour[0], it.visual.colour[1], it.visual.colour[2], 1.0);
    if (!it.visual.mesh.empty()) {
      const auto& e = meshes.get(it.visual.mesh);
      it.mesh = e.id;
      it.positions = e.positions;
      it.lo = e.lo;
      it.hi = e.hi;
    } else if (it.visual.shape == "box" || it.visual.shape == "sphere" || it.visual.shape == "ellipsoid") {
      it.lo = Vec3::Constant(-1);
      it.hi = Vec3::Constant(1);
    } else {  // cylinder (z 0..1); a capsule's caps reach one radius beyond: r / l in the unit frame
      const double cap = it.visual.shape == "capsule" ? it.visual.size[0] / it.visual.size[2] : 0.0;
      it.lo = Vec3(-1, -1, -cap);
      it.hi = Vec3(1, 1, 1 + cap);
    }
    if (it.owner < 0 && !joint_frame(model_.joints[static_cast<size_t>(-it.owner - 1)], poses_.at(poses_.t_begin()).attachments[static_cast<size_t>(-it.owner - 1)]))
      throw ConfigError((run_dir / case_dir / rf::kModel).string() + ": joint " + model_.joints[static_cast<size_t>(-it.owner - 1)].name +
                        " has visuals but no point and two axes among its attachments");
  }
  // the force elements drawn: two points a line between them (a spring), one point with a force
  // direction an arrow (a body load); the rest (gravity, joint dampers, rotational springs) nothing
  for (size_t k = 0; k < model_.forces.size(); ++k) {
    const auto& fe = model_.forces[k];
    ForceItem fi;
    fi.element = k;
    for (const auto& p : fe.points) fi.points.push_back({model_.body(p.body), v3(p.local)});
    if (fe.points.size() == 2) {
      force_items_.push_back(std::move(fi));
    } else if (fe.points.size() == 1 && fe.force && v3(*fe.force).norm() > 0) {
      fi.direction = v3(*fe.force).normalized();
      force_items_.push_back(std::move(fi));
    }
  }
  observe_ = model_.body(model_.observe);
  if (observe_ < 0 && !model_.bodies.empty()) observe_ = 0;
  if (observe_ >= 0) track_ = poses_.body_track(observe_);
  // the bounds of the whole motion, and points on the drawn geometry at up to 400 instants of it
  // (a round shape by points on its surface, a box or mesh by the corners of its box)
  bounds_ = {Vec3::Constant(1e300), Vec3::Constant(-1e300)};
  lowest_ = 1e300;
  const auto& times = poses_.times();
  const size_t every = std::max<size_t>(1, times.size() / 400);
  for (size_t i = 0; i < times.size(); ++i) {
    const Pose p = poses_.at(times[i]);
    const bool sample = i % every == 0 || i + 1 == times.size();
    for (const auto& it : items_) {
      const auto G = owner_frame(it, p);
      if (!G) continue;
      const Mat4 M = *G * it.local;
      grow(bounds_, M, it.lo, it.hi);
      if (!sample) continue;
      lowest_ = std::min(lowest_, lowest_z(it, M));
      const bool round = it.mesh < 0 && it.visual.shape != "box";
      std::vector<Vec3> pts;
      for (int k = 0; k < 8; ++k) {
        const Vec3 c(k & 1 ? it.hi.x() : it.lo.x(), k & 2 ? it.hi.y() : it.lo.y(), k & 4 ? it.hi.z() : it.lo.z());
        pts.push_back(round && it.visual.shape != "cylinder" && it.visual.shape != "capsule" ? Vec3(c / std::sqrt(3.0)) : c);
      }
      if (round)
        for (int a = 0; a < 3; ++a)
          for (double sgn : {-1.0, 1.0}) {
            Vec3 e = Vec3::Zero();
            e(a) = sgn;
            if (it.visual.shape == "cylinder" || it.visual.shape == "capsule") e.z() = a == 2 ? (sgn < 0 ? it.lo.z() : it.hi.z()) : 0.5;
            pts.push_back(e);
          }
      for (const auto& q : pts) cloud_.push_back(M.topLeftCorner<3, 3>() * q + M.topRightCorner<3, 1>());
    }
    for (size_t k = 0; k < force_items_.size(); ++k)
      for (const Vec3& q : force_points(k, p)) {
        bounds_.first = bounds_.first.cwiseMin(q);
        bounds_.second = bounds_.second.cwiseMax(q);
        if (sample) cloud_.push_back(q);
      }
  }
  if (lowest_ > 1e299) lowest_ = bounds_.first.z() < 1e299 ? bounds_.first.z() : 0.0;
  // markers in proportion to the motion, unless the settings give their size
  const double extent = std::max((bounds_.second - bounds_.first).maxCoeff(), 1e-6);
  marker_ = settings.markers_m.value_or(extent / 60.0);
  if (std::filesystem::exists(run_dir / case_dir / rf::kTimeseries)) {
    const io::Table t = rf::read_timeseries(run_dir, case_dir);
    // an element's outputs are <element>.<output>: the first element that reports a latitude
    int cl = -1, cg = -1;
    for (size_t c = 0; c < t.columns.size() && cl < 0; ++c) {
      const std::string& n = t.columns[c];
      if (n.size() > 13 && n.compare(n.size() - 13, 13, ".latitude_deg") == 0) {
        cl = static_cast<int>(c);
        cg = t.column(n.substr(0, n.size() - 13) + ".longitude_deg");
      }
    }
    const int ct = t.column("t");
    if (ct >= 0 && cl >= 0 && cg >= 0)
      for (const auto& row : t.rows) {
        ts_t_.push_back(row[static_cast<size_t>(ct)]);
        ts_lat_.push_back(row[static_cast<size_t>(cl)]);
        ts_lon_.push_back(row[static_cast<size_t>(cg)]);
      }
    // each drawn force element's force: its output <element>.force_N (docs/LAYOUT.md "timeseries.csv")
    bool any = false;
    for (auto& fi : force_items_) {
      const int c = t.column(model_.forces[fi.element].name + ".force_N");
      if (ct < 0 || c < 0) continue;
      for (const auto& row : t.rows) {
        const double v = row[static_cast<size_t>(c)];
        fi.force.push_back(v);
        if (std::abs(v) > force_max_) force_max_ = std::abs(v);
      }
      any = true;
    }
    if (any)
      for (const auto& row : t.rows) force_t_.push_back(row[static_cast<size_t>(ct)]);
  }
}

double CaseScene::lowest_z(const Item& it, const Mat4& M) const {
  const Eigen::RowVector3d m = M.block<1, 3>(2, 0);  // z of a point u of the unit geometry: m u + M(2, 3)
  const double z0 = M(2, 3);
  if (it.positions) {
    double lo = 1e300;
    const auto& p = *it.positions;
    for (size_t k = 0; k + 2 < p.size(); k += 3) lo = std::min(lo, m[0] * p[k] + m[1] * p[k + 1] + m[2] * p[k + 2]);
    return z0 + lo;
  }
  const std::string& s = it.visual.shape;
  if (s == "box") return z0 - m.cwiseAbs().sum();                 // the lowest corner of [-1, 1]³
  if (s == "cylinder" || s == "capsule") {                          // radius 1 about z, z 0..1
    const double ring = std::hypot(m[0], m[1]);
    double lo = z0 + std::min(0.0, m[2]) - ring;
    if (s == "capsule") {  // the caps: spheres of the radius at both ends (the unit frame's z scaled by r / l)
      const double cap = Eigen::RowVector3d(m[0], m[1], m[2] * it.visual.size[0] / it.visual.size[2]).norm();
      lo = std::min(lo, z0 + std::min(0.0, m[2]) - cap);
    }
    return lo;
  }
  return z0 - m.norm();  // sphere, ellipsoid: the unit sphere under M
}

std::optional<Mat4> CaseScene::owner_frame(const Item& it, const Pose& pose) const {
  if (it.owner >= 0) return body_frame(pose.bodies[static_cast<size_t>(it.owner)]);
  const auto j = static_cast<size_t>(-it.owner - 1);
  return joint_frame(model_.joints[j], pose.attachments[j]);
}

Vec3 CaseScene::com(double t, const std::string& body) const {
  const int b = model_.body(body);
  if (b < 0) throw Error("no body " + body);
  return poses_.at(t).bodies[static_cast<size_t>(b)].r;
}

Camera CaseScene::camera(const CameraSpec& spec, double t, double aspect) const {
  const Vec3 up = v3(spec.up);
  if (!spec.view.empty()) {
    auto [back, vup] = view_direction(spec.view);
    return framing_camera(back, vup, spec.fov_deg, cloud_, aspect);
  }
  Camera c;
  c.up = up;
  c.fov_y_deg = spec.fov_deg;
  if (spec.orbit) {
    const int b = model_.body(spec.body);
    if (b < 0) throw ConfigError("render: camera " + spec.name + ": orbit/body: expected a body of the model, got \"" + spec.body + "\"");
    c.target = poses_.at(t).bodies[static_cast<size_t>(b)].r;
    const double az = (spec.azimuth_deg + 360.0 * spec.turns_per_s * (t - poses_.t_begin())) * M_PI / 180, el = spec.elevation_deg * M_PI / 180;
    c.eye = c.target + spec.distance_m * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  } else {
    c.eye = v3(spec.eye);
    c.target = v3(spec.target);
  }
  if ((c.eye - c.target).normalized().cross(c.up.normalized()).norm() < 1e-6)
    throw ConfigError("render: camera " + spec.name + ": expected an up vector not along the line of sight");
  return c;
}

void CaseScene::add_static(Frame& f) const {
  if (!floor_.enabled) return;
  // a floor under the whole motion, sized to it, in steps of 1-2-5 x 10^n, unless the settings say
  const auto& [lo, hi] = bounds_;
  const double span = std::max((hi - lo).head<2>().maxCoeff(), 1e-3);
  const double raw = span / 10, p10 = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p10;
  const double step = floor_.step_m.value_or((m < 2 ? 1 : m < 5 ? 2 : 5) * p10);
  const double x0 = floor_.x_m ? (*floor_.x_m)[0] : std::floor(lo.x() / step) * step;
  const double x1 = floor_.x_m ? (*floor_.x_m)[1] : std::ceil(hi.x() / step) * step;
  const double y0 = floor_.y_m ? (*floor_.y_m)[0] : std::floor(lo.y() / step) * step;
  const double y1 = floor_.y_m ? (*floor_.y_m)[1] : std::ceil(hi.y() / step) * step;
  const double z = floor_.z_m.value_or(lowest_);
  const double len = floor_.axes_m.value_or(0.1 * span), r = len / 40;
  DrawLines grid;
  grid.colour = Vec4(0.78, 0.80, 0.83, 1.0);
  for (double x = x0; x <= x1 + 1e-9 * step; x += step) grid.points.insert(grid.points.end(), {Vec3(x, y0, z), Vec3(x, y1, z)});
  for (double y = y0; y <= y1 + 1e-9 * step; y += step) grid.points.insert(grid.points.end(), {Vec3(x0, y, z), Vec3(x1, y, z)});
  f.lines.push_back(grid);
  if (!(len > 0)) return;
  // global axes triad at the origin: x red, y green, z blue
  f.prims.push_back({Prim::Cylinder, cylinder_between(Vec3::Zero(), Vec3(len, 0, 0), r), Vec4(0.85, 0.15, 0.15, 1), false});
  f.prims.push_back({Prim::Cylinder, cylinder_between(Vec3::Zero(), Vec3(0, len, 0), r), Vec4(0.15, 0.65, 0.2, 1), false});
  f.prims.push_back({Prim::Cylinder, cylinder_between(Vec3::Zero(), Vec3(0, 0, len), r), Vec4(0.15, 0.3, 0.85, 1), false});
  f.prims.push_back({Prim::Sphere, sphere_at(Vec3::Zero(), 2 * r), Vec4(0.3, 0.3, 0.3, 1), false});
}

void CaseScene::add_item(Frame& f, const Item& it, const Mat4& G, const Vec4& colour) const {
  const Mat4 M = G * it.local;
  if (it.mesh >= 0) {
    f.meshes.push_back({it.mesh, M, colour});
    return;
  }
  const std::string& s = it.visual.shape;
  if (s == "box") {
    f.prims.push_back({Prim::Box, M, colour, false});
  } else if (s == "cylinder" || s == "capsule") {
    f.prims.push_back({Prim::Cylinder, M, colour, false});
    if (s == "capsule")  // the caps: spheres of the cylinder's radius at both ends
      for (double z : {0.0, 1.0}) {
        Mat4 C = Mat4::Identity();
        const Vec3 end = M.topLeftCorner<3, 3>() * Vec3(0, 0, z) + M.topRightCorner<3, 1>();
        C.topLeftCorner<3, 3>() = M.topLeftCorner<3, 3>() * Vec3(1, 1, it.visual.size[0] / it.visual.size[2]).asDiagonal();
        C.topRightCorner<3, 1>() = end;
        f.prims.push_back({Prim::Sphere, C, colour, false});
      }
  } else {
    f.prims.push_back({Prim::Sphere, M, colour, false});
  }
}

void CaseScene::add_visuals(Frame& f, const Pose& pose, double tint, const Pose* drawn) const {
  for (const auto& it : items_) {
    const auto G = owner_frame(it, pose);
    if (!G) continue;
    // a visual that sits where it was already drawn (a ground-fixed body) is not ghosted again
    if (drawn) {
      const auto D = owner_frame(it, *drawn);
      if (D && (*G - *D).norm() < 1e-9) continue;
    }
    Vec4 c = it.colour;
    c.head<3>() = (1 - tint) * c.head<3>() + tint * Vec3::Ones();
    add_item(f, it, *G, c);
  }
}

void CaseScene::add_markers(Frame& f, const Pose& pose) const {
  // each joint's attachments as its registry entry declares them: a sphere at each point, each
  // axis through the point on its body, and the link between points on different bodies; the
  // first attachment's body orange, the other purple
  const double r = marker_, h = 18.75 * r;
  const Vec4 first = kFirstBody, other = kOtherBody;
  for (size_t j = 0; j < model_.joints.size(); ++j) {
    const auto& atts = model_.joints[j].attachments;
    const auto& x = pose.attachments[j];
    if (atts.empty()) continue;
    auto point_on = [&](const std::string& body) -> const Vec3* {
      for (size_t k = 0; k < atts.size(); ++k)
        if (!atts[k].axis && atts[k].body == body) return &x[k];
      for (size_t k = 0; k < atts.size(); ++k)
        if (!atts[k].axis) return &x[k];
      return nullptr;
    };
    for (size_t k = 0; k < atts.size(); ++k) {
      if (!atts[k].axis) continue;
      const Vec3* p = point_on(atts[k].body);
      if (p) f.prims.push_back({Prim::Cylinder, cylinder_between(*p - h * x[k], *p + h * x[k], 0.45 * r), atts[k].body == atts[0].body ? first : other, false});
    }
    const Vec3* prev = nullptr;
    std::string prev_body;
    for (size_t k = 0; k < atts.size(); ++k) {
      if (atts[k].axis) continue;
      if (prev && prev_body != atts[k].body && (x[k] - *prev).norm() > 1e-6)
        f.prims.push_back({Prim::Cylinder, cylinder_between(*prev, x[k], 0.7 * r), kLink, false});
      prev = &x[k];
      prev_body = atts[k].body;
    }
    for (size_t k = 0; k < atts.size(); ++k)
      if (!atts[k].axis) f.prims.push_back({Prim::Sphere, sphere_at(x[k], r), atts[k].body == atts[0].body ? first : other, false});
  }
  for (const auto& b : pose.bodies) f.prims.push_back({Prim::Sphere, sphere_at(b.r, 1.25 * r), kCom, true});
}

std::vector<Vec3> CaseScene::force_points(size_t k, const Pose& pose) const {
  std::vector<Vec3> out;
  for (const auto& [b, local] : force_items_[k].points) {
    const BodyPose& bp = pose.bodies[static_cast<size_t>(b)];
    out.push_back(bp.r + euler_to_A(bp.p) * local);
  }
  return out;
}

double CaseScene::force_at(size_t k, double t) const {
  const auto& f = force_items_[k].force;
  if (f.empty()) return 0.0;
  if (f.size() == 1 || t <= force_t_.front()) return f.front();
  if (t >= force_t_.back()) return f.back();
  const size_t hi = static_cast<size_t>(std::upper_bound(force_t_.begin(), force_t_.end(), t) - force_t_.begin());
  const size_t lo = hi - 1;
  const double w = (t - force_t_[lo]) / (force_t_[hi] - force_t_[lo]);
  return (1 - w) * f[lo] + w * f[hi];
}

void CaseScene::add_forces(Frame& f, const Pose& pose, double t) const {
  const double r = 0.6 * marker_;
  for (size_t k = 0; k < force_items_.size(); ++k) {
    const ForceItem& fi = force_items_[k];
    const double force = force_at(k, t);
    const Vec4 colour = fi.force.empty() ? kNoSeries : force_colour(force_max_ > 0 ? std::abs(force) / force_max_ : 0.0);
    const std::vector<Vec3> x = force_points(k, pose);
    if (fi.direction.isZero()) {  // a line between its two ends
      if ((x[1] - x[0]).norm() > 1e-9) f.flat_prims.push_back({Prim::Cylinder, cylinder_between(x[0], x[1], r), colour, false});
      continue;
    }
    // an arrow from the point along the force, 15 marker radii long at the case's largest |force|:
    // a shaft and a head of stacked discs narrowing to its tip
    if (fi.force.empty() || !(force_max_ > 0) || force == 0.0) continue;
    const double len = 15.0 * marker_ * std::abs(force) / force_max_;
    const Vec3 d = (force > 0 ? 1.0 : -1.0) * fi.direction, tip = x[0] + len * d;
    const double head = std::min(4.0 * marker_, 0.5 * len);
    f.flat_prims.push_back({Prim::Cylinder, cylinder_between(x[0], tip - head * d, r), colour, false});
    const int steps = 6;
    for (int i = 0; i < steps; ++i) {
      const Vec3 a = tip - head * d + (head * i / steps) * d, b = a + (head / steps) * d;
      f.flat_prims.push_back({Prim::Cylinder, cylinder_between(a, b, 3.0 * r * (steps - i) / steps), colour, false});
    }
  }
}

void CaseScene::add_trail(Frame& f, double t) const {
  if (track_.size() < 2) return;
  DrawLines trail;
  trail.strip = true;
  trail.on_top = true;
  trail.width_px = 3;
  trail.colour = kTrail;
  const auto& ts = poses_.times();
  for (size_t i = 0; i < ts.size() && ts[i] <= t + 1e-12; ++i) trail.points.push_back(track_[i]);
  if (!trail.points.empty() && ts.front() < t) trail.points.push_back(poses_.at(t).bodies[static_cast<size_t>(observe_)].r);
  f.lines.push_back(trail);
}

void CaseScene::add_annotations(Frame& f, bool trail) const {
  f.scale_bar = scale_bar_;
  f.triad = triad_;
  if (!legend_) return;
  // an entry for each kind of marker this model draws (add_markers), named by what it shows
  bool axis_first = false, axis_other = false, point_first = false, point_other = false, link = false;
  const Pose p0 = poses_.at(poses_.t_begin());
  for (size_t j = 0; j < model_.joints.size(); ++j) {
    const auto& atts = model_.joints[j].attachments;
    std::string prev_body;
    const Vec3* prev = nullptr;
    for (size_t k = 0; k < atts.size(); ++k) {
      const bool first = atts[k].body == atts[0].body;
      (atts[k].axis ? (first ? axis_first : axis_other) : (first ? point_first : point_other)) = true;
      if (atts[k].axis) continue;
      if (prev && prev_body != atts[k].body && (p0.attachments[j][k] - *prev).norm() > 1e-6) link = true;
      prev = &p0.attachments[j][k];
      prev_body = atts[k].body;
    }
  }
  auto what = [](bool axis, bool point) { return std::string(axis && point ? "joint axis, point" : axis ? "joint axis" : "joint point"); };
  if (axis_first || point_first) f.legend.push_back({what(axis_first, point_first) + " on body j", kFirstBody, Swatch::Bar});
  if (axis_other || point_other) f.legend.push_back({what(axis_other, point_other) + " on body i", kOtherBody, Swatch::Bar});
  if (link) f.legend.push_back({"link between joint points", kLink, Swatch::Bar});
  bool series = false, unseries = false;
  for (const auto& fi : force_items_) (fi.force.empty() ? unseries : series) = true;
  if (series) f.legend.push_back({fmt("force magnitude, 0 to %.3g N", force_max_), force_colour(1.0), Swatch::Ramp});
  if (unseries) f.legend.push_back({"force element (no force series)", kNoSeries, Swatch::Bar});
  if (!model_.bodies.empty()) f.legend.push_back({"centre of mass", kCom, Swatch::Dot});
  if (trail && track_.size() >= 2) f.legend.push_back({"trail of " + model_.bodies[static_cast<size_t>(observe_)].name + "'s centre of mass", kTrail, Swatch::Line});
}

Frame CaseScene::frame(double t, const Camera& cam, bool overlay, bool trail) const {
  Frame f;
  f.camera = cam;
  const Pose pose = poses_.at(t);
  add_static(f);
  add_visuals(f, pose, 0.0, nullptr);
  add_markers(f, pose);
  add_forces(f, pose, t);
  if (trail) add_trail(f, t);
  if (overlay) {
    add_annotations(f, trail);
    f.overlay.push_back(label_);
    f.overlay.push_back(fmt("t = %.3f s", t));
    if (!ts_t_.empty()) {
      const size_t i = static_cast<size_t>(std::lower_bound(ts_t_.begin(), ts_t_.end(), t - 1e-9) - ts_t_.begin());
      const size_t k = std::min(i, ts_t_.size() - 1);
      f.overlay.push_back(fmt("latitude %.1f deg, longitude %.1f deg", ts_lat_[k], ts_lon_[k]));
    }
  }
  return f;
}

Frame CaseScene::strip(const std::vector<double>& times, const Camera& cam, bool overlay, bool trail) const {
  Frame f;
  f.camera = cam;
  if (times.empty()) return f;
  add_static(f);
  // the last pose at full colour first (it wins depth ties), then earlier poses ghosted lighter
  const Pose last = poses_.at(times.back());
  add_visuals(f, last, 0.0, nullptr);
  const size_t n = times.size();
  for (size_t k = n - 1; k-- > 0;) {
    const double tint = 0.15 + 0.55 * (1.0 - static_cast<double>(k) / static_cast<double>(std::max<size_t>(n - 1, 1)));
    add_visuals(f, poses_.at(times[k]), tint, &last);
  }
  add_markers(f, last);
  add_forces(f, last, times.back());
  if (trail) add_trail(f, times.back());
  if (overlay) {
    add_annotations(f, trail);
    f.overlay.push_back(label_);
    f.overlay.push_back(n > 1 ? fmt("t = %.2f .. %.2f s", times.front(), times.back()) + fmt(", every %.2f s", (times.back() - times.front()) / static_cast<double>(n - 1))
                              : fmt("t = %.3f s", times.front()));
  }
  return f;
}

Frame CaseScene::panel(double t, const Camera& cam, bool label, bool trail, bool annotate) const {
  Frame f = frame(t, cam, false, trail);
  if (annotate) add_annotations(f, trail);
  if (label) f.texts.push_back({"t = " + time_label(t) + " s", 0.5, 0.03, 0.5, 0.0, 26, Vec4(0.08, 0.08, 0.08, 1)});
  return f;
}

Frame CaseScene::silhouette(double t, const Camera& cam, const std::string& body) const {
  Frame f;
  f.camera = cam;
  f.flat_ids = true;
  f.background = Vec4(0, 0, 0, 1);
  const Pose pose = poses_.at(t);
  for (const auto& it : items_) {
    if (body != "*" && (it.owner < 0 || model_.bodies[static_cast<size_t>(it.owner)].name != body)) continue;
    if (auto G = owner_frame(it, pose)) add_item(f, it, *G, Vec4(1, 1, 1, 1));
  }
  return f;
}

}  // namespace talus::render
