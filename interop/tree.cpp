// A talus model as a kinematic tree (see tree.h and docs/interop.md).
#include "interop/tree.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <optional>

#include "core/spring_damper.h"
#include "core/system.h"
#include "io/errors.h"
#include "io/io.h"
#include "io/joint_frame.h"
#include "runner/model.h"

namespace talus::interop {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;
using json = nlohmann::json;

namespace {

using Mapper = std::function<std::vector<TreeJoint>(const Tree& t, const Edge& e, int parent)>;

struct Mapping {
  TreeJointMapping info;
  Mapper map;  // nullptr: not a joint of the child body (ground_fixed attaches to the world, constant_angle locks)
};

const std::vector<Mapping>& mappings() {
  static const std::vector<Mapping> m = {
      {{"ground_fixed", "a child of the world with no joint"}, nullptr},
      {{"constant_angle", "removes the hinge of a revolute joint about the same axis between the same two bodies (a weld)"}, nullptr},
      {{"revolute", "a hinge through P about the axis"},
       [](const Tree& t, const Edge& e, int) { return std::vector<TreeJoint>{{e.name, "hinge", t.point(e, "Pj"), t.axis(e, "si")}}; }},
      {{"prismatic", "a slide joint through P along the axis"},
       [](const Tree& t, const Edge& e, int) { return std::vector<TreeJoint>{{e.name, "slide", t.point(e, "Pj"), t.axis(e, "si")}}; }},
      {{"spherical", "a ball joint at P"},
       [](const Tree& t, const Edge& e, int) { return std::vector<TreeJoint>{{e.name, "ball", t.point(e, "Pj"), Vector3d::UnitZ()}}; }},
      {{"universal", "two hinges through P: first the parent's axis, then the child's"},
       [](const Tree& t, const Edge& e, int parent) {
         const Vector3d P = t.point(e, "Pj");
         const TreeJoint j{e.name + "_j", "hinge", P, t.axis(e, "sj")}, i{e.name + "_i", "hinge", P, t.axis(e, "si")};
         return parent == e.j ? std::vector<TreeJoint>{j, i} : std::vector<TreeJoint>{i, j};
       }},
      {{"modified_universal", "two hinges: about s_j through P_j, then about s_i through P_i (the massless link is the frame between them)"},
       [](const Tree& t, const Edge& e, int parent) {
         const TreeJoint j{e.name + "_j", "hinge", t.point(e, "Pj"), t.axis(e, "sj")};
         const TreeJoint i{e.name + "_i", "hinge", t.point(e, "Pi"), t.axis(e, "si")};
         return parent == e.j ? std::vector<TreeJoint>{j, i} : std::vector<TreeJoint>{i, j};
       }},
  };
  return m;
}

const Mapping* find_mapping(const std::string& type) {
  for (const Mapping& m : mappings())
    if (m.info.type == type) return &m;
  return nullptr;
}

Vector3d json_vec(const json& v) { return Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()); }

// a visual as the model builder resolved it into the frame it moves with (runner/visuals.h)
TreeVisual tree_visual(const json& v) {
  TreeVisual tv;
  tv.name = v.value("name", "");
  auto v3 = [&](const char* key, const Vector3d& dflt) { return v.contains(key) ? json_vec(v[key]) : dflt; };
  tv.mesh = v.value("mesh", "");
  tv.shape = v.value("shape", "");
  if (tv.shape == "box") tv.size = v3("size_m", Vector3d::Zero());
  else if (tv.shape == "ellipsoid") tv.size = v3("semi_axes_m", Vector3d::Zero());
  else if (tv.shape == "sphere") tv.size = Vector3d::Constant(v.value("radius_m", 0.0));
  else if (!tv.shape.empty()) tv.size = Vector3d(v.value("radius_m", 0.0), v.value("radius_m", 0.0), v.value("length_m", 0.0));
  tv.scale = v3("scale", Vector3d::Ones());
  tv.position = v3("position_m", Vector3d::Zero());
  tv.colour = v3("colour", Vector3d::Constant(0.8));
  if (v.contains("rotation"))
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) tv.R(r, c) = v["rotation"][static_cast<size_t>(r)][static_cast<size_t>(c)].get<double>();
  return tv;
}

}  // namespace

const std::vector<TreeJointMapping>& tree_joint_mappings() {
  static const std::vector<TreeJointMapping> out = [] {
    std::vector<TreeJointMapping> v;
    for (const Mapping& m : mappings()) v.push_back(m.info);
    return v;
  }();
  return out;
}

Vector3d Tree::point(const Edge& e, const std::string& attachment) const {
  const auto& a = e.at.at(attachment);
  const Pose& p = poses[static_cast<size_t>(a.body)];
  return p.r + p.A() * a.local;
}

Vector3d Tree::axis(const Edge& e, const std::string& attachment) const {
  const auto& a = e.at.at(attachment);
  return (poses[static_cast<size_t>(a.body)].A() * a.local).normalized();
}

std::optional<Pose> Tree::joint_frame(const Edge& e) const {
  std::vector<std::pair<bool, Vector3d>> global;
  for (const auto& a : e.ordered) {
    const Pose& p = poses[static_cast<size_t>(a.body)];
    global.emplace_back(a.axis, a.axis ? Vector3d(p.A() * a.local) : Vector3d(p.r + p.A() * a.local));
  }
  const std::optional<io::JointFrame> F = io::joint_frame(global);
  if (!F) return std::nullopt;
  Pose f;
  f.r = F->origin;
  f.q = Quaterniond(F->axes);
  return f;
}

std::vector<TreeJoint> Tree::joints_of(int k) const {
  const size_t uk = static_cast<size_t>(k);
  if (free_body[uk] || parent_edge[uk] < 0 || welded[static_cast<size_t>(parent_edge[uk])]) return {};
  const Edge& e = edges[static_cast<size_t>(parent_edge[uk])];
  const Mapping* m = find_mapping(e.type);
  return m && m->map ? m->map(*this, e, parent[uk]) : std::vector<TreeJoint>{};
}

std::vector<double> Tree::rates_of(int k) const {
  const size_t uk = static_cast<size_t>(k);
  const std::vector<TreeJoint> js = joints_of(k);
  const Vector3d w_rel = omega[uk] - (parent[uk] >= 0 ? omega[static_cast<size_t>(parent[uk])] : Vector3d::Zero());
  if (js.size() == 1 && js[0].type == "slide") {
    // the child's velocity relative to the point of the parent where its centre of mass is
    Vector3d v_rel = vel[uk];
    if (parent[uk] >= 0) {
      const size_t p = static_cast<size_t>(parent[uk]);
      v_rel -= vel[p] + omega[p].cross(poses[uk].r - poses[p].r);
    }
    return {v_rel.dot(js[0].axis)};
  }
  if (js.size() == 1 && js[0].type == "ball") {
    const Vector3d wl = poses[uk].A().transpose() * w_rel;
    return {wl.x(), wl.y(), wl.z()};
  }
  if (js.empty()) return {};
  Eigen::MatrixXd axes(3, static_cast<long>(js.size()));
  for (size_t h = 0; h < js.size(); ++h) axes.col(static_cast<long>(h)) = js[h].axis;
  const Eigen::VectorXd r = axes.completeOrthogonalDecomposition().solve(w_rel);
  return std::vector<double>(r.data(), r.data() + r.size());
}

double Tree::link_mass() const { return 1e-9 * *std::min_element(mass.begin(), mass.end()); }

double Tree::link_inertia() const {
  double m = 1e300;
  for (const Vector3d& i : inertia) m = std::min(m, i.minCoeff());
  return 1e-9 * m;
}

std::vector<std::vector<int>> Tree::children() const {
  std::vector<std::vector<int>> c(names.size() + 1);
  for (size_t k = 0; k < names.size(); ++k) c[parent[k] < 0 ? names.size() : static_cast<size_t>(parent[k])].push_back(static_cast<int>(k));
  return c;
}

Tree build_tree(const json& model, const std::string& doc_file, const std::string& format) {
  const io::JsonDoc doc = io::JsonDoc::parse(model.dump(), doc_file);
  runner::Errors errors;
  std::optional<runner::Model> built = runner::build_model(doc, doc.root(), errors);
  if (!built || !errors.empty()) {
    std::string msg;
    for (const std::string& m : errors.messages()) msg += (msg.empty() ? "" : "\n") + m;
    throw ConfigError(msg.empty() ? doc_file + ": the model does not build" : msg);
  }
  const core::System& sys = *built->system;
  const json& resolved = built->resolved;
  const size_t nb = sys.bodies().size();
  Tree t;
  t.name = resolved.value("name", "talus");
  t.observe = resolved.value("observe", "");
  Eigen::VectorXd q, v;
  sys.initial_coordinates(q, v);
  t.poses.resize(nb);
  t.vel.resize(nb);
  t.omega.resize(nb);
  for (size_t k = 0; k < nb; ++k) {
    const long o = static_cast<long>(k);
    t.poses[k].r = q.segment<3>(7 * o);
    const Vector4d p = q.segment<4>(7 * o + 3);
    t.poses[k].q = Quaterniond(p[0], p[1], p[2], p[3]).normalized();
    t.vel[k] = v.segment<3>(6 * o);
    t.omega[k] = v.segment<3>(6 * o + 3);
    t.names.push_back(sys.bodies()[k].name);
    t.mass.push_back(sys.bodies()[k].mass);
    t.inertia.push_back(sys.bodies()[k].inertia);
  }
  // visuals, as the model builder resolved them into their body's frame (runner/visuals.h)
  t.visuals.resize(nb);
  const json& rbodies = resolved.value("bodies", json::array());
  for (size_t k = 0; k < nb && k < rbodies.size(); ++k)
    for (const json& v : rbodies[k].value("visuals", json::array())) t.visuals[k].push_back(tree_visual(v));

  // joints: edges of the tree, locks, loops
  const json& rjoints = resolved.value("joints", json::array());
  std::vector<size_t> locks;
  for (size_t c = 0; c < sys.constraints().size(); ++c) {
    const core::Constraint& con = *sys.constraints()[c];
    std::string type;
    for (const json& j : rjoints)
      if (j.value("name", "") == con.name) type = j.value("type", "");
    const Mapping* m = find_mapping(type);
    if (!m) {
      t.unmapped.push_back("joints/" + con.name + ": no " + format + " mapping for the joint type \"" + type + "\"");
      continue;
    }
    if (type == "constant_angle") { locks.push_back(c); continue; }
    Edge e;
    e.name = con.name;
    e.type = type;
    const auto bs = con.bodies();
    e.i = bs[0];
    e.j = bs.size() > 1 ? bs[1] : -1;
    for (const auto& a : con.attachments()) {
      e.at[a.name] = a;
      e.ordered.push_back(a);
    }
    for (const json& j : rjoints)
      if (j.value("name", "") == con.name)
        for (const json& v : j.value("visuals", json::array())) e.visuals.push_back(tree_visual(v));
    t.edges.push_back(e);
  }
  // breadth-first from the world; bodies it does not reach get a free joint
  t.parent.assign(nb, -2);  // -2: not reached yet
  t.parent_edge.assign(nb, -1);
  t.free_body.assign(nb, false);
  std::vector<bool> used(t.edges.size(), false);
  std::deque<int> queue;
  for (size_t e = 0; e < t.edges.size(); ++e) {
    const size_t b = static_cast<size_t>(t.edges[e].i);
    if (t.edges[e].j == -1 && t.parent[b] == -2) {
      t.parent[b] = -1;
      t.parent_edge[b] = static_cast<int>(e);
      used[e] = true;
      queue.push_back(t.edges[e].i);
    }
  }
  auto grow = [&]() {
    while (!queue.empty()) {
      const int b = queue.front();
      queue.pop_front();
      for (size_t e = 0; e < t.edges.size(); ++e) {
        if (used[e] || t.edges[e].j == -1) continue;
        int other = -1;
        if (t.edges[e].i == b) other = t.edges[e].j;
        else if (t.edges[e].j == b) other = t.edges[e].i;
        if (other < 0 || t.parent[static_cast<size_t>(other)] != -2) continue;
        t.parent[static_cast<size_t>(other)] = b;
        t.parent_edge[static_cast<size_t>(other)] = static_cast<int>(e);
        used[e] = true;
        queue.push_back(other);
      }
    }
  };
  grow();
  for (size_t k = 0; k < nb; ++k)
    if (t.parent[k] == -2) {
      t.parent[k] = -1;
      t.free_body[k] = true;
      queue.push_back(static_cast<int>(k));
      grow();
    }
  for (size_t e = 0; e < t.edges.size(); ++e)
    if (!used[e]) t.loops.push_back(e);
  // locks: a constant_angle between the two bodies of a revolute tree edge about the same axis
  t.welded.assign(t.edges.size(), false);
  for (size_t c : locks) {
    const core::Constraint& con = *sys.constraints()[c];
    const auto bs = con.bodies();
    Vector3d axis = Vector3d::Zero();
    for (const json& j : rjoints)
      if (j.value("name", "") == con.name && j.contains("axis")) axis = json_vec(j["axis"]).normalized();
    bool done = false;
    for (size_t e = 0; e < t.edges.size() && !done; ++e) {
      if (!used[e] || t.edges[e].type != "revolute") continue;
      const bool same = (t.edges[e].i == bs[0] && t.edges[e].j == bs[1]) || (t.edges[e].i == bs[1] && t.edges[e].j == bs[0]);
      if (same && std::abs(std::abs(t.axis(t.edges[e], "si").dot(axis)) - 1.0) < 1e-9) {
        t.welded[e] = true;
        done = true;
      }
    }
    if (!done) t.unmapped.push_back("joints/" + con.name + ": a constant_angle that locks no revolute joint of the tree has no " + format + " mapping");
  }
  // forces: gravity is the format's; linear spring-dampers are listed for the format to carry;
  // every other enabled element is unmapped
  bool has_gravity = false;
  for (const json& f : resolved.value("forces", json::array())) {
    if (!f.value("enabled", true)) continue;
    if (f.value("type", "") == "gravity") { has_gravity = true; continue; }
    const core::SpringDamper* sd = nullptr;
    for (const auto& fe : sys.forces())
      if (fe->name == f.value("name", "") && fe->enabled) sd = dynamic_cast<const core::SpringDamper*>(fe.get());
    if (sd && sd->params().law == core::SpringDamper::Law::kLinear && sd->params().actuator == 0.0) {
      const auto at = sd->attachments();
      TreeSpring spring{sd->name, at[0].body, at[1].body, at[0].local, at[1].local, sd->params().rest_length, sd->params().stiffness,
                        sd->params().damping};
      t.springs.push_back(spring);
      continue;
    }
    t.unmapped.push_back("forces/" + f.value("name", "") + ": no " + format + " mapping for the force type \"" + f.value("type", "") + "\"" +
                         (sd ? " (only a linear spring-damper without actuator force)" : ""));
  }
  if (has_gravity && resolved.contains("gravity_m_s2")) t.gravity = json_vec(resolved["gravity_m_s2"]);
  return t;
}

}  // namespace talus::interop
