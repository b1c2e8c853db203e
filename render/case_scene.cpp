#include "render/case_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/errors.h"
#include "io/io.h"

namespace talus::render {

MeshSet MeshSet::load(const std::filesystem::path& placement_file, Renderer& r) {
  MeshSet s;
  s.placement = load_placement(placement_file);
  for (const auto& m : s.placement.meshes) {
    s.meshes.push_back(load_mesh(m.file));
    s.ids.push_back(r.add_mesh(s.meshes.back()));
  }
  return s;
}

CaseScene::CaseScene(const MeshSet& meshes, const std::filesystem::path& dir, std::string label, bool strict)
    : meshes_(meshes), label_(std::move(label)) {
  const auto model_file = dir / "model.json";
  model_ = parse_model(io::JsonDoc::load(model_file).root(), model_file.string());
  poses_ = Poses::load(dir / "poses.csv", model_);
  pose0_ = poses_.at(poses_.t_begin());
  for (const auto& b : model_.bodies) semi_axes_.push_back(equal_inertia_ellipsoid(b.mass, b.inertia));
  try {
    for (const auto& m : meshes_.placement.meshes) {
      initial_.push_back(initial_mesh_transform(meshes_.placement, m, model_, model_file.string()));
      follow_transform(m.follows, model_, pose0_, pose0_);  // fails early when the model lacks what a mesh follows
    }
  } catch (const ConfigError&) {
    if (strict) throw;
    use_meshes_ = false;  // the default placement is another model's: draw this one's own shapes
    initial_.clear();
  }
  observe_ = model_.body(model_.observe);
  if (observe_ < 0 && !model_.bodies.empty()) observe_ = 0;
  if (observe_ >= 0) track_ = poses_.body_track(observe_);
  const auto ts = dir / "timeseries.csv";
  if (std::filesystem::exists(ts)) {
    const io::Table t = io::read_csv(ts);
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
  }
}

Vec3 CaseScene::com(double t, const std::string& body) const {
  const int b = model_.body(body);
  if (b < 0) throw Error("no body " + body);
  return poses_.at(t).bodies[static_cast<size_t>(b)].r;
}

void CaseScene::add_static(Frame& f) const {
  DrawLines grid;
  grid.colour = Vec4(0.78, 0.80, 0.83, 1.0);
  double x0 = -0.30, x1 = 0.50, y0 = -0.30, y1 = 0.30, step = 0.05, z = 0.0, len = 0.06, r = 0.0015;
  if (!use_meshes_) {
    // a floor under the whole motion, sized to it, in steps of 1-2-5 x 10^n
    const auto [lo, hi] = motion_bounds();
    const double span = std::max((hi - lo).head<2>().maxCoeff(), 1e-3);
    const double raw = span / 10, p10 = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p10;
    step = (m < 2 ? 1 : m < 5 ? 2 : 5) * p10;
    x0 = std::floor(lo.x() / step) * step; x1 = std::ceil(hi.x() / step) * step;
    y0 = std::floor(lo.y() / step) * step; y1 = std::ceil(hi.y() / step) * step;
    z = lo.z();
    len = 0.1 * span;
    r = 0.02 * len;
  }
  for (double x = x0; x <= x1 + 1e-9 * step; x += step) grid.points.insert(grid.points.end(), {Vec3(x, y0, z), Vec3(x, y1, z)});
  for (double y = y0; y <= y1 + 1e-9 * step; y += step) grid.points.insert(grid.points.end(), {Vec3(x0, y, z), Vec3(x1, y, z)});
  f.lines.push_back(grid);
  // global axes triad at the origin: x red, y green, z blue
  f.prims.push_back({Prim::Cylinder, cylinder_between(Vec3::Zero(), Vec3(len, 0, 0), r), Vec4(0.85, 0.15, 0.15, 1), false});
  f.prims.push_back({Prim::Cylinder, cylinder_between(Vec3::Zero(), Vec3(0, len, 0), r), Vec4(0.15, 0.65, 0.2, 1), false});
  f.prims.push_back({Prim::Cylinder, cylinder_between(Vec3::Zero(), Vec3(0, 0, len), r), Vec4(0.15, 0.3, 0.85, 1), false});
  f.prims.push_back({Prim::Sphere, sphere_at(Vec3::Zero(), 2 * r), Vec4(0.3, 0.3, 0.3, 1), false});
}

std::pair<Vec3, Vec3> CaseScene::motion_bounds() const {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (double t : poses_.times()) {
    const Pose p = poses_.at(t);
    for (size_t k = 0; k < p.bodies.size(); ++k) {
      const double r = semi_axes_[k].maxCoeff();
      lo = lo.cwiseMin(p.bodies[k].r - Vec3::Constant(r));
      hi = hi.cwiseMax(p.bodies[k].r + Vec3::Constant(r));
    }
    for (const auto& [name, j] : p.joints) {
      lo = lo.cwiseMin(j.Pj).cwiseMin(j.Pi);
      hi = hi.cwiseMax(j.Pj).cwiseMax(j.Pi);
    }
  }
  return {lo, hi};
}

Camera CaseScene::camera(const std::string& name, double aspect) const {
  if (use_meshes_) return named_camera(name);
  const auto [lo, hi] = motion_bounds();
  return framing_camera(name, lo, hi, aspect);
}

void CaseScene::add_ellipsoids(Frame& f, const Pose& pose, double tint, bool flat) const {
  static const Vec3 palette[] = {{0.35, 0.55, 0.85}, {0.85, 0.55, 0.30}, {0.45, 0.75, 0.45}, {0.75, 0.45, 0.70}, {0.80, 0.75, 0.35}};
  for (size_t k = 0; k < pose.bodies.size(); ++k) {
    Mat4 M = Mat4::Identity();
    M.topLeftCorner<3, 3>() = euler_to_A(pose.bodies[k].p) * semi_axes_[k].asDiagonal();
    M.topRightCorner<3, 1>() = pose.bodies[k].r;
    Vec3 c = flat ? Vec3::Ones() : palette[k % 5];
    c = (1 - tint) * c + tint * Vec3::Ones();
    f.prims.push_back({Prim::Sphere, M, Vec4(c.x(), c.y(), c.z(), 1), false});
  }
}

void CaseScene::add_bones(Frame& f, const Pose& pose, double tint, const Pose* drawn) const {
  if (!use_meshes_) {
    add_ellipsoids(f, pose, tint, false);
    return;
  }
  for (size_t k = 0; k < meshes_.placement.meshes.size(); ++k) {
    const auto& m = meshes_.placement.meshes[k];
    const Mat4 G = follow_transform(m.follows, model_, pose0_, pose);
    // a mesh that sits where it was already drawn (the ground-fixed leg) is not ghosted again
    if (drawn && (G - follow_transform(m.follows, model_, pose0_, *drawn)).norm() < 1e-9) continue;
    Vec4 c = m.colour;
    c.head<3>() = (1 - tint) * c.head<3>() + tint * Vec3::Ones();
    f.meshes.push_back({meshes_.ids[k], G * initial_[k], c});
  }
}

void CaseScene::add_markers(Frame& f, const Pose& pose) const {
  for (const auto& [name, j] : pose.joints) {
    const double h = 0.075;
    if (j.axes) {
      f.prims.push_back({Prim::Cylinder, cylinder_between(j.Pj - h * j.sj, j.Pj + h * j.sj, 0.0018), Vec4(0.95, 0.55, 0.10, 1), false});
      f.prims.push_back({Prim::Cylinder, cylinder_between(j.Pi - h * j.si, j.Pi + h * j.si, 0.0018), Vec4(0.55, 0.25, 0.80, 1), false});
    }
    if ((j.Pi - j.Pj).norm() > 1e-6)
      f.prims.push_back({Prim::Cylinder, cylinder_between(j.Pj, j.Pi, 0.0028), Vec4(0.25, 0.25, 0.28, 1), false});
    f.prims.push_back({Prim::Sphere, sphere_at(j.Pj, 0.0040), Vec4(0.95, 0.55, 0.10, 1), false});
    f.prims.push_back({Prim::Sphere, sphere_at(j.Pi, 0.0040), Vec4(0.55, 0.25, 0.80, 1), false});
  }
  for (const auto& b : pose.bodies) {
    f.prims.push_back({Prim::Sphere, sphere_at(b.r, 0.0050), Vec4(0.10, 0.10, 0.10, 1), true});
  }
}

void CaseScene::add_trail(Frame& f, double t) const {
  if (track_.size() < 2) return;
  DrawLines trail;
  trail.strip = true;
  trail.on_top = true;
  trail.width_px = 3;
  trail.colour = Vec4(0.85, 0.1, 0.1, 1);
  const auto& ts = poses_.times();
  for (size_t i = 0; i < ts.size() && ts[i] <= t + 1e-12; ++i) trail.points.push_back(track_[i]);
  if (!trail.points.empty() && ts.front() < t) trail.points.push_back(poses_.at(t).bodies[static_cast<size_t>(observe_)].r);
  f.lines.push_back(trail);
}

namespace {
std::string fmt(const char* f, double a, double b = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

Frame CaseScene::frame(double t, const Camera& cam, bool overlay, bool trail) const {
  Frame f;
  f.camera = cam;
  const Pose pose = poses_.at(t);
  add_static(f);
  add_bones(f, pose, 0.0, nullptr);
  add_markers(f, pose);
  if (trail) add_trail(f, t);
  if (overlay) {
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
  add_bones(f, last, 0.0, nullptr);
  const size_t n = times.size();
  for (size_t k = n - 1; k-- > 0;) {
    const double tint = 0.15 + 0.55 * (1.0 - static_cast<double>(k) / static_cast<double>(std::max<size_t>(n - 1, 1)));
    add_bones(f, poses_.at(times[k]), tint, &last);
  }
  add_markers(f, last);
  if (trail) add_trail(f, times.back());
  if (overlay) {
    f.overlay.push_back(label_);
    f.overlay.push_back(n > 1 ? fmt("t = %.2f .. %.2f s", times.front(), times.back()) + fmt(", every %.2f s", (times.back() - times.front()) / static_cast<double>(n - 1))
                              : fmt("t = %.3f s", times.front()));
  }
  return f;
}

Frame CaseScene::silhouette(double t, const Camera& cam, const std::string& body) const {
  Frame f;
  f.camera = cam;
  f.flat_ids = true;
  f.background = Vec4(0, 0, 0, 1);
  const Pose pose = poses_.at(t);
  if (!use_meshes_) {  // every body's shape (body "*") or one body's
    Frame g;
    add_ellipsoids(g, pose, 0.0, true);
    for (size_t k = 0; k < g.prims.size(); ++k)
      if (body == "*" || model_.bodies[k].name == body) f.prims.push_back(g.prims[k]);
    return f;
  }
  for (size_t k = 0; k < meshes_.placement.meshes.size(); ++k) {
    const auto& m = meshes_.placement.meshes[k];
    if (m.follows != "body:" + body) continue;
    f.meshes.push_back({meshes_.ids[k], follow_transform(m.follows, model_, pose0_, pose) * initial_[k], Vec4(1, 1, 1, 1)});
  }
  return f;
}

}  // namespace talus::render
