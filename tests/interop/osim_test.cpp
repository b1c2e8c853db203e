// The OpenSim export, tested by structure and by kinematics since OpenSim cannot be installed here:
// the file is read back with an XML parser (expat); every body is there with its mass and inertia,
// every joint with its two frames, its coordinates and its spatial transform. Then the file's own
// kinematics are evaluated as OpenSim defines them (parent offset frame, body-fixed rotations
// about the transform's axes, child offset frame): at zero coordinates every body is where talus
// puts it, and at other coordinate values the bodies still satisfy talus's joint equations Φ = 0
// (the modified universal joint's four, evaluated by talus's own constraint).
#include <expat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "core/system.h"
#include "interop/osim.h"
#include "io/io.h"
#include "runner/experiment.h"
#include "runner/model.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Node {
  std::string tag;
  std::map<std::string, std::string> attrs;
  std::string text;
  std::vector<std::unique_ptr<Node>> kids;
  Node* parent = nullptr;
  const Node* child(const std::string& t) const {
    for (const auto& k : kids)
      if (k->tag == t) return k.get();
    return nullptr;
  }
  std::vector<const Node*> all(const std::string& t) const {
    std::vector<const Node*> out;
    std::function<void(const Node*)> walk = [&](const Node* n) {
      if (n->tag == t) out.push_back(n);
      for (const auto& k : n->kids) walk(k.get());
    };
    walk(this);
    return out;
  }
  std::string value(const std::string& t) const {
    const Node* c = child(t);
    return c ? c->text : std::string();
  }
};

struct Parser {
  Node root;
  Node* cur = &root;
};

std::unique_ptr<Node> parse(const std::string& xml) {
  auto p = std::make_unique<Parser>();
  XML_Parser x = XML_ParserCreate(nullptr);
  XML_SetUserData(x, p.get());
  XML_SetElementHandler(
      x,
      [](void* d, const XML_Char* tag, const XML_Char** a) {
        auto* ps = static_cast<Parser*>(d);
        auto n = std::make_unique<Node>();
        n->tag = tag;
        for (int i = 0; a[i]; i += 2) n->attrs[a[i]] = a[i + 1];
        n->parent = ps->cur;
        Node* raw = n.get();
        ps->cur->kids.push_back(std::move(n));
        ps->cur = raw;
      },
      [](void* d, const XML_Char*) {
        auto* ps = static_cast<Parser*>(d);
        ps->cur = ps->cur->parent;
      });
  XML_SetCharacterDataHandler(x, [](void* d, const XML_Char* s, int len) { static_cast<Parser*>(d)->cur->text.append(s, static_cast<size_t>(len)); });
  const bool ok = XML_Parse(x, xml.data(), static_cast<int>(xml.size()), 1) == XML_STATUS_OK;
  XML_ParserFree(x);
  EXPECT_TRUE(ok);
  auto out = std::make_unique<Node>();
  std::swap(out->kids, p->root.kids);
  for (auto& k : out->kids) k->parent = out.get();
  return out;
}

std::vector<double> numbers(const std::string& s) {
  std::istringstream in(s);
  std::vector<double> v;
  double d;
  while (in >> d) v.push_back(d);
  return v;
}
Vector3d v3(const std::string& s) {
  const auto v = numbers(s);
  EXPECT_EQ(v.size(), 3u) << s;
  return v.size() == 3 ? Vector3d(v[0], v[1], v[2]) : Vector3d::Zero();
}

// a pose: rotation frame -> ground, origin in ground
struct X {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  X operator*(const X& b) const { return {R * b.R, p + R * b.p}; }
  X inv() const { return {R.transpose(), -(R.transpose() * p)}; }
};

X offset(const Node* f) {
  const Vector3d a = v3(f->value("orientation"));
  X x;
  x.R = (Eigen::AngleAxisd(a.x(), Vector3d::UnitX()) * Eigen::AngleAxisd(a.y(), Vector3d::UnitY()) * Eigen::AngleAxisd(a.z(), Vector3d::UnitZ()))
            .toRotationMatrix();
  x.p = v3(f->value("translation"));
  return x;
}

// the bodies' poses in ground from the file's joints and the coordinates' values (default 0)
std::map<std::string, X> poses(const Node& doc, const std::map<std::string, double>& q) {
  std::map<std::string, X> body;
  body["/ground"] = X();
  const auto joints = doc.all("JointSet")[0]->all("objects")[0];
  std::vector<const Node*> list;
  for (const auto& k : joints->kids) list.push_back(k.get());
  // resolve in passes: a joint whose parent frame's body is known gives its child's pose
  for (size_t pass = 0; pass < list.size(); ++pass)
    for (const Node* j : list) {
      std::map<std::string, const Node*> frames;
      for (const Node* f : j->all("PhysicalOffsetFrame")) frames[f->attrs.at("name")] = f;
      const Node* fp = frames.at(j->value("socket_parent_frame"));
      const Node* fc = frames.at(j->value("socket_child_frame"));
      const std::string pb = fp->value("socket_parent"), cb = fc->value("socket_parent");
      if (!body.count(pb) || body.count(cb)) continue;
      X motion;
      if (const Node* st = j->child("SpatialTransform")) {
        for (const auto& ax : st->kids) {
          const std::string name = ax->attrs.at("name");
          const std::string coord = ax->value("coordinates");
          const double value = coord.empty() ? 0.0 : (q.count(coord) ? q.at(coord) : 0.0);
          const Vector3d a = v3(ax->value("axis"));
          if (name.rfind("rotation", 0) == 0) motion.R = motion.R * Eigen::AngleAxisd(value, a.normalized()).toRotationMatrix();
          else motion.p += value * a;
        }
      }
      body[cb] = body[pb] * offset(fp) * motion * offset(fc).inv();
    }
  return body;
}

// ‖Φ‖ of talus's joint equations with every body where the file's kinematics puts it (`moved`)
double phi_at(const talus::core::System& sys, const Eigen::VectorXd& q, std::map<std::string, X>& moved) {
  Eigen::VectorXd qm = q, vm = Eigen::VectorXd::Zero(6 * sys.nb());
  for (int k = 0; k < sys.nb(); ++k) {
    const X& x = moved["/bodyset/" + sys.bodies()[static_cast<size_t>(k)].name];
    const Eigen::Quaterniond e(x.R);
    qm.segment<3>(7 * k) = x.p;
    qm.segment<4>(7 * k + 3) = Eigen::Vector4d(e.w(), e.x(), e.y(), e.z());
  }
  talus::core::State s;
  talus::core::make_state(sys.nb(), qm.data(), vm.data(), 0.0, s);
  Eigen::VectorXd phi, gamma;
  Eigen::MatrixXd D;
  sys.assemble(s, phi, D, gamma);
  return phi.norm();
}

TEST(Osim, BodiesJointsAndCoordinatesReadBackWithTheirNumbers) {
  const auto ex = talus::runner::load_experiment(fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/paper.json");
  const talus::runner::CaseSpec* c = nullptr;
  for (const auto* k : ex.all_cases())
    if (k->dir() == "free-motion/modified") c = k;
  ASSERT_NE(c, nullptr);
  const auto r = talus::interop::export_osim(c->model, ex.model_doc.file(), false);
  const auto doc = parse(r.text);
  const Node* osim = doc->child("OpenSimDocument");
  ASSERT_NE(osim, nullptr);
  EXPECT_EQ(osim->attrs.at("Version"), "40000");
  const Node* model = osim->child("Model");
  EXPECT_EQ(v3(model->value("gravity")), Vector3d(0, 0, -9.81));
  // bodies with mass and principal inertias
  std::map<std::string, const Node*> bodies;
  for (const Node* b : model->all("Body")) bodies[b->attrs.at("name")] = b;
  for (const json& b : c->model["bodies"]) {
    const std::string n = b["name"];
    ASSERT_TRUE(bodies.count(n)) << n;
    EXPECT_EQ(numbers(bodies[n]->value("mass"))[0], b["mass_kg"].get<double>());
    const auto in = numbers(bodies[n]->value("inertia"));
    ASSERT_EQ(in.size(), 6u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(in[static_cast<size_t>(k)], b["inertia_kg_m2"][static_cast<size_t>(k)].get<double>());
    EXPECT_EQ(v3(bodies[n]->value("mass_center")), Vector3d::Zero());
  }
  // the massless link: a body far lighter than any other, noted as an approximation
  ASSERT_TRUE(bodies.count("ankle_link"));
  EXPECT_LT(numbers(bodies["ankle_link"]->value("mass"))[0], 1e-8 * 0.2051);
  EXPECT_FALSE(r.notes.empty());
  // joints, coordinates with the names of the time series' joint coordinates
  std::map<std::string, const Node*> coords;
  for (const Node* k : model->all("Coordinate")) coords[k->attrs.at("name")] = k;
  EXPECT_EQ(coords.size(), 2u);
  EXPECT_TRUE(coords.count("ankle_j"));
  EXPECT_TRUE(coords.count("ankle_i"));
  EXPECT_EQ(model->all("WeldJoint").size(), 2u);    // the leg to the ground, the toes to the foot
  EXPECT_EQ(model->all("CustomJoint").size(), 2u);  // the two hinges of the modified joint

  // kinematics: at zero coordinates every body is where talus puts it
  talus::runner::Errors errors;
  const auto built = talus::runner::build_model(ex.model_doc, c->model, errors);
  ASSERT_TRUE(built && errors.empty());
  const talus::core::System& sys = *built->system;
  Eigen::VectorXd q, v;
  sys.initial_coordinates(q, v);
  auto at_zero = poses(*model, {});
  for (int k = 0; k < sys.nb(); ++k) {
    const std::string path = "/bodyset/" + sys.bodies()[static_cast<size_t>(k)].name;
    ASSERT_TRUE(at_zero.count(path)) << path;
    const Eigen::Vector4d e = q.segment<4>(7 * k + 3);
    const Matrix3d A = Eigen::Quaterniond(e[0], e[1], e[2], e[3]).normalized().toRotationMatrix();
    EXPECT_LT((at_zero[path].p - q.segment<3>(7 * k)).norm(), 1e-12) << path;
    EXPECT_LT((at_zero[path].R - A).norm(), 1e-12) << path;
  }
  // at other coordinates the file's bodies satisfy talus's joint equations
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{0.3, -0.2}, {-0.7, 0.9}, {1.2, 0.4}}) {
    auto moved = poses(*model, {{"ankle_j", a}, {"ankle_i", b}});
    EXPECT_LT(phi_at(sys, q, moved), 1e-12) << "coordinates " << a << ", " << b;
    // and the motion is real: the foot has moved
    EXPECT_GT((moved["/bodyset/main_foot"].p - at_zero["/bodyset/main_foot"].p).norm(), 1e-3);
  }
}

TEST(Osim, TheClassicalJointIsOneCustomJointOfTwoRotations) {
  const auto ex = talus::runner::load_experiment(fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/paper.json");
  const talus::runner::CaseSpec* c = nullptr;
  for (const auto* k : ex.all_cases())
    if (k->dir() == "free-motion/classical") c = k;
  ASSERT_NE(c, nullptr);
  const auto r = talus::interop::export_osim(c->model, ex.model_doc.file(), false);
  const auto doc = parse(r.text);
  const Node* model = doc->child("OpenSimDocument")->child("Model");
  ASSERT_EQ(model->all("CustomJoint").size(), 1u);
  EXPECT_EQ(model->all("Coordinate").size(), 2u);
  talus::runner::Errors errors;
  const auto built = talus::runner::build_model(ex.model_doc, c->model, errors);
  ASSERT_TRUE(built && errors.empty());
  const talus::core::System& sys = *built->system;
  Eigen::VectorXd q, v;
  sys.initial_coordinates(q, v);
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{0.0, 0.0}, {0.5, -0.3}, {-1.0, 1.1}}) {
    auto moved = poses(*model, {{"ankle_j", a}, {"ankle_i", b}});
    EXPECT_LT(phi_at(sys, q, moved), 1e-12) << "coordinates " << a << ", " << b;
  }
}

}  // namespace

namespace {
// every visual is attached geometry of its body, on an offset frame that puts it where talus draws
// it: the file's frame (translation, X-Y-Z orientation as OpenSim composes it) against the model's
// resolved visual; OpenSim's cylinder runs along its frame's y, so that axis is the visual's z
void geometry_matches_visuals(const fs::path& model_file) {
  const talus::io::JsonDoc mdoc = talus::io::JsonDoc::load(model_file);
  talus::runner::Errors errors;
  const auto built = talus::runner::build_model(mdoc, mdoc.root(), errors);
  ASSERT_TRUE(built && errors.empty());
  const fs::path out_dir = fs::temp_directory_path() / ("talus-osim-geometry-" + std::to_string(::getpid()));
  fs::create_directories(out_dir);
  const auto r = talus::interop::export_osim(mdoc.root(), mdoc.file(), false, out_dir);
  const auto doc = parse(r.text);
  std::map<std::string, const Node*> bodies;
  for (const Node* b : doc->child("OpenSimDocument")->child("Model")->all("Body")) bodies[b->attrs.at("name")] = b;
  int pieces = 0;
  for (const json& b : built->resolved["bodies"]) {
    const std::string name = b["name"];
    ASSERT_TRUE(bodies.count(name)) << name;
    const json vis = b.value("visuals", json::array());
    const Node* comps = bodies[name]->child("components");
    if (vis.empty()) { EXPECT_EQ(comps, nullptr) << name; continue; }
    ASSERT_NE(comps, nullptr) << name;
    std::vector<const Node*> frames;
    for (const auto& k : comps->kids)
      if (k->tag == "PhysicalOffsetFrame") frames.push_back(k.get());
    size_t f = 0;
    for (const json& v : vis) {
      ASSERT_LT(f, frames.size()) << name;
      const Node* fr = frames[f++];
      EXPECT_EQ(fr->value("socket_parent"), "/bodyset/" + name);
      const X x = offset(fr);
      const Vector3d pos(v["position_m"][0].get<double>(), v["position_m"][1].get<double>(), v["position_m"][2].get<double>());
      Matrix3d R;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R(i, j) = v["rotation"][static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>();
      EXPECT_LT((x.p - pos).norm(), 1e-12) << fr->attrs.at("name");
      const Node* g = fr->child("attached_geometry");
      ASSERT_NE(g, nullptr);
      ASSERT_FALSE(g->kids.empty());
      const Node* piece = g->kids.front().get();
      EXPECT_EQ(piece->value("socket_frame"), "..");
      ++pieces;
      if (v.contains("mesh")) {
        EXPECT_EQ(piece->tag, "Mesh");
        EXPECT_LT((x.R - R).norm(), 1e-12);
        // the mesh file, named relative to the .osim file's folder, is the model's
        EXPECT_TRUE(fs::equivalent(out_dir / piece->value("mesh_file"), v["mesh"].get<std::string>())) << piece->value("mesh_file");
        if (v.contains("scale")) {
          for (int a = 0; a < 3; ++a) EXPECT_EQ(numbers(piece->value("scale_factors"))[static_cast<size_t>(a)], v["scale"][static_cast<size_t>(a)].get<double>());
        }
      } else if (v["shape"] == "box") {
        EXPECT_EQ(piece->tag, "Brick");
        EXPECT_LT((x.R - R).norm(), 1e-12);
        for (int a = 0; a < 3; ++a)
          EXPECT_DOUBLE_EQ(2 * numbers(piece->value("half_lengths"))[static_cast<size_t>(a)], v["size_m"][static_cast<size_t>(a)].get<double>());
      } else if (v["shape"] == "sphere") {
        EXPECT_EQ(piece->tag, "Sphere");
        EXPECT_EQ(numbers(piece->value("radius"))[0], v["radius_m"].get<double>());
      } else if (v["shape"] == "ellipsoid") {
        EXPECT_EQ(piece->tag, "Ellipsoid");
        EXPECT_LT((x.R - R).norm(), 1e-12);
      } else {  // cylinder, capsule (and its two caps on their own frames)
        EXPECT_EQ(piece->tag, "Cylinder");
        EXPECT_LT((x.R.col(1) - R.col(2)).norm(), 1e-12) << "OpenSim's cylinder axis (y) is the visual's z";
        EXPECT_DOUBLE_EQ(2 * numbers(piece->value("half_height"))[0], v["length_m"].get<double>());
        if (v["shape"] == "capsule")
          for (int end : {-1, 1}) {
            ASSERT_LT(f, frames.size());
            const X cap = offset(frames[f++]);
            EXPECT_LT((cap.p - (pos + 0.5 * end * v["length_m"].get<double>() * R.col(2))).norm(), 1e-12);
          }
      }
    }
    EXPECT_EQ(f, frames.size()) << name;
  }
  // a modified joint's visuals (its talus bone) are attached geometry of its link body, where talus
  // draws them at the initial state: in the frame of the joint's first point, first axis and second
  // axis made perpendicular (docs/LAYOUT.md), computed here from its attachments
  Eigen::VectorXd q0, v0;
  built->system->initial_coordinates(q0, v0);
  const auto at_zero = poses(*doc, {});
  int joint_pieces = 0;
  for (const json& j : built->resolved["joints"]) {
    if (!j.contains("visuals") || j["type"] != "modified_universal") continue;
    const std::string link = j["name"].get<std::string>() + "_link";
    ASSERT_TRUE(bodies.count(link)) << link;
    ASSERT_TRUE(at_zero.count("/bodyset/" + link));
    const talus::core::Constraint* con = nullptr;
    for (const auto& c : built->system->constraints())
      if (c->name == j["name"].get<std::string>()) con = c.get();
    ASSERT_NE(con, nullptr);
    std::vector<Vector3d> points, axes;
    for (const auto& a : con->attachments()) {
      const long o = static_cast<long>(a.body);
      const Matrix3d A = Eigen::Quaterniond(q0(7 * o + 3), q0(7 * o + 4), q0(7 * o + 5), q0(7 * o + 6)).normalized().toRotationMatrix();
      if (a.axis) axes.push_back(A * a.local);
      else points.push_back(q0.segment<3>(7 * o) + A * a.local);
    }
    ASSERT_TRUE(!points.empty() && axes.size() >= 2);
    Matrix3d F;
    F.col(0) = axes[0].normalized();
    F.col(1) = (axes[1] - axes[1].dot(F.col(0)) * F.col(0)).normalized();
    F.col(2) = F.col(0).cross(F.col(1));
    const Node* comps = bodies[link]->child("components");
    ASSERT_NE(comps, nullptr) << link;
    std::vector<const Node*> frames;
    for (const auto& k : comps->kids)
      if (k->tag == "PhysicalOffsetFrame") frames.push_back(k.get());
    ASSERT_EQ(frames.size(), j["visuals"].size()) << link;
    for (size_t n = 0; n < frames.size(); ++n) {
      const json& v = j["visuals"][n];
      const Vector3d pos(v["position_m"][0].get<double>(), v["position_m"][1].get<double>(), v["position_m"][2].get<double>());
      Matrix3d R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R(a, b) = v["rotation"][static_cast<size_t>(a)][static_cast<size_t>(b)].get<double>();
      EXPECT_EQ(frames[n]->value("socket_parent"), "/bodyset/" + link);
      const X g = at_zero.at("/bodyset/" + link) * offset(frames[n]);
      EXPECT_LT((g.p - (points[0] + F * pos)).norm(), 1e-12) << link;
      if (v.contains("mesh")) {
        EXPECT_LT((g.R - F * R).norm(), 1e-12) << link;
      }
      ++joint_pieces;
    }
  }
  if (model_file.stem() == "foot_leg") {
    EXPECT_EQ(joint_pieces, 1) << "the talus bone on the link body";
  }
  std::printf("%s: %d visuals as attached geometry, %d of them a joint's on its link body\n", model_file.filename().c_str(), pieces + joint_pieces,
              joint_pieces);
  fs::remove_all(out_dir);
}
}  // namespace

TEST(Osim, VisualsAreAttachedGeometryWhereTalusDrawsThem) {
  geometry_matches_visuals(fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/models/foot_leg.json");
  geometry_matches_visuals(fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/examples/models/crane.json");
}

// a prismatic joint: a custom joint whose one coordinate translates along the axis (the flyball
// governor's slider on its shaft, docs/benchmarks.md A05); its spring-dampers have no OpenSim
// mapping yet, so they are named and the export stops unless partial. At zero coordinates every
// body is where talus puts it; at other values of the four coordinates the file's bodies satisfy
// talus's joint equations, and the slider has moved along the shaft by its coordinate's value
TEST(Osim, APrismaticJointIsACustomJointTranslatingAlongItsAxis) {
  const auto ex = talus::runner::load_experiment(fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/benchmarks/a05.json");
  const talus::runner::CaseSpec& c = *ex.all_cases().front();
  try {
    talus::interop::export_osim(c.model, ex.model_doc.file(), false);
    ADD_FAILURE() << "exported spring-dampers OpenSim cannot carry";
  } catch (const talus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("forces/spring1: no OpenSim mapping"), std::string::npos) << e.what();
  }
  const auto r = talus::interop::export_osim(c.model, ex.model_doc.file(), true);
  EXPECT_EQ(r.unmapped.size(), 2u);
  const auto doc = parse(r.text);
  const Node* model = doc->child("OpenSimDocument")->child("Model");
  std::map<std::string, const Node*> coords;
  for (const Node* k : model->all("Coordinate")) coords[k->attrs.at("name")] = k;
  ASSERT_TRUE(coords.count("slide"));
  EXPECT_EQ(coords["slide"]->value("motion_type"), "translational");
  talus::runner::Errors errors;
  const auto built = talus::runner::build_model(ex.model_doc, c.model, errors);
  ASSERT_TRUE(built && errors.empty());
  const talus::core::System& sys = *built->system;
  Eigen::VectorXd q, v;
  sys.initial_coordinates(q, v);
  const auto at_zero = poses(*model, {});
  for (int k = 0; k < sys.nb(); ++k) {
    const std::string path = "/bodyset/" + sys.bodies()[static_cast<size_t>(k)].name;
    ASSERT_TRUE(at_zero.count(path)) << path;
    EXPECT_LT((at_zero.at(path).p - q.segment<3>(7 * k)).norm(), 1e-12) << path;
  }
  for (const double s : {0.1, -0.2}) {
    auto moved = poses(*model, {{"spin", 0.4}, {"hinge1", 0.2}, {"hinge2", -0.3}, {"slide", s}});
    EXPECT_LT(phi_at(sys, q, moved), 1e-12) << "slide " << s;
    // the shaft stands along z: the slider's height changes by the coordinate
    EXPECT_NEAR(moved["/bodyset/slider"].p.z() - at_zero.at("/bodyset/slider").p.z(), s, 1e-12);
  }
}
