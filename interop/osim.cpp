// OpenSim 4 export (see osim.h and docs/interop.md).
#include "interop/osim.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>

#include <Eigen/Geometry>

#include "interop/tree.h"
#include "interop/xml_text.h"
#include "io/errors.h"

namespace talus::interop {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {


// OpenSim's orientation of a frame: body-fixed X-Y-Z angles (R = Rx(a) Ry(b) Rz(c))
Vector3d xyz_angles(const Matrix3d& R) { return R.eulerAngles(0, 1, 2); }

// a frame of the model: a body (or the ground) and a pose in it
struct Frame {
  std::string name, parent_path;  // "/ground" or "/bodyset/<body>"
  Vector3d translation = Vector3d::Zero();
  Matrix3d R = Matrix3d::Identity();  // offset frame -> the body's frame
};

// `geometry`: the frame's attached geometry (its elements, indented for ind + 4), if any
std::string frame_xml(const Frame& f, const std::string& ind, const std::string& geometry = "") {
  std::string s = ind + "<PhysicalOffsetFrame name=\"" + xml_escape(f.name) + "\">\n" + ind + "  <socket_parent>" + xml_escape(f.parent_path) +
                  "</socket_parent>\n" + ind + "  <translation>" + vec(f.translation) + "</translation>\n" + ind + "  <orientation>" +
                  vec(xyz_angles(f.R)) + "</orientation>\n";
  if (!geometry.empty()) s += ind + "  <attached_geometry>\n" + geometry + ind + "  </attached_geometry>\n";
  return s + ind + "</PhysicalOffsetFrame>\n";
}

struct Coordinate {
  std::string name;
  double value = 0.0, speed = 0.0;
  bool rotational = true;
};

std::string coordinate_xml(const Coordinate& c, const std::string& ind) {
  return ind + "<Coordinate name=\"" + xml_escape(c.name) + "\">\n" + ind + "  <motion_type>" + (c.rotational ? "rotational" : "translational") +
         "</motion_type>\n" + ind + "  <default_value>" + num(c.value) + "</default_value>\n" + ind + "  <default_speed_value>" +
         num(c.speed) + "</default_speed_value>\n" + ind + "  <range>" + (c.rotational ? "-6.2831853071795862 6.2831853071795862" : "-10 10") +
         "</range>\n" + ind + "  <clamped>false</clamped>\n" + ind + "  <locked>false</locked>\n" + ind + "</Coordinate>\n";
}

// one TransformAxis: a coordinate's identity function, or the constant 0
std::string axis_xml(const std::string& name, const Vector3d& axis, const std::string& coordinate, const std::string& ind) {
  std::string s = ind + "<TransformAxis name=\"" + name + "\">\n" + ind + "  <coordinates>" + xml_escape(coordinate) + "</coordinates>\n" + ind +
                  "  <axis>" + vec(axis) + "</axis>\n";
  if (coordinate.empty()) s += ind + "  <Constant name=\"function\"><value>0</value></Constant>\n";
  else s += ind + "  <LinearFunction name=\"function\"><coefficients>1 0</coefficients></LinearFunction>\n";
  return s + ind + "</TransformAxis>\n";
}

// three independent rotation axes whose first ones are `given` (unit vectors in the parent offset frame)
std::vector<Vector3d> complete_axes(std::vector<Vector3d> given) {
  const Vector3d units[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  for (const Vector3d& c : units) {
    if (given.size() == 3) break;
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (size_t k = 0; k < given.size(); ++k) M.col(static_cast<long>(k)) = given[k];
    M.col(static_cast<long>(given.size())) = c;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M.leftCols(static_cast<long>(given.size() + 1)));
    if (lu.rank() == static_cast<long>(given.size() + 1)) given.push_back(c);
  }
  return given;
}

}  // namespace

OsimResult export_osim(const nlohmann::json& model, const std::string& doc_file, bool partial,
                       const std::filesystem::path& out_dir) {
  const Tree t = build_tree(model, doc_file, "OpenSim");
  OsimResult out;
  out.unmapped = t.unmapped;
  for (const std::string& n : t.notes) out.notes.push_back(n);
  for (const TreeSpring& sp : t.springs) out.unmapped.push_back("forces/" + sp.name + ": no OpenSim mapping for the force type \"spring_damper\" yet");
  for (size_t e : t.loops)
    out.unmapped.push_back("joints/" + t.edges[e].name + ": a " + t.edges[e].type + " joint closing a loop has no OpenSim mapping yet");
  if (!out.unmapped.empty() && !partial) {
    std::string msg = doc_file + ": cannot be written as an OpenSim model exactly (use --partial to leave these out):";
    for (const std::string& u : out.unmapped) msg += "\n  " + u;
    throw ConfigError(msg);
  }
  const size_t nb = t.names.size();
  const double link_mass = t.link_mass(), link_inertia = t.link_inertia();

  std::string bodies, joints;
  const std::string I6 = "        ", I8 = "          ", I10 = "            ";
  // a body's visuals: each on its own offset frame of the body, in the body's frame (its centre of
  // mass and principal axes, as talus's)
  auto geometry_xml = [&](const std::string& body, const std::vector<TreeVisual>& visuals) {
    std::string g;
    const std::string I14 = I10 + "    ", I16 = I14 + "  ";
    for (size_t n = 0; n < visuals.size(); ++n) {
      const TreeVisual& v = visuals[n];
      std::string label = v.name;  // a component name: letters, digits and '_'
      for (char& ch : label)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      const std::string frame = body + "_visual" + std::to_string(n + 1) + (label.empty() ? "" : "_" + label);
      auto appearance = [&] { return I16 + "<Appearance><color>" + vec(v.colour) + "</color></Appearance>\n"; };
      auto piece = [&](const std::string& type, const std::string& name, const std::string& keys) {
        return I14 + "<" + type + " name=\"" + xml_escape(name) + "\">\n" + I16 + "<socket_frame>..</socket_frame>\n" + keys + appearance() + I14 + "</" + type + ">\n";
      };
      // OpenSim's cylinder runs along its frame's y, talus's along z: the frame turned +90 deg about x
      const bool round = v.shape == "cylinder" || v.shape == "capsule";
      const Matrix3d R = round ? Matrix3d(v.R * Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix()) : v.R;
      std::string pieces;
      if (!v.mesh.empty()) {
        pieces = piece("Mesh", frame + "_mesh", I16 + "<scale_factors>" + vec(v.scale) + "</scale_factors>\n" + I16 + "<mesh_file>" +
                                                    xml_escape(mesh_reference(v.mesh, out_dir)) + "</mesh_file>\n");
      } else if (v.shape == "box") {
        pieces = piece("Brick", frame + "_brick", I16 + "<half_lengths>" + vec(0.5 * v.size) + "</half_lengths>\n");
      } else if (v.shape == "sphere") {
        pieces = piece("Sphere", frame + "_sphere", I16 + "<radius>" + num(v.size.x()) + "</radius>\n");
      } else if (v.shape == "ellipsoid") {
        pieces = piece("Ellipsoid", frame + "_ellipsoid", I16 + "<radii>" + vec(v.size) + "</radii>\n");
      } else if (round) {
        pieces = piece("Cylinder", frame + "_cylinder", I16 + "<radius>" + num(v.size.x()) + "</radius>\n" + I16 + "<half_height>" +
                                                            num(0.5 * v.size.z()) + "</half_height>\n");
      }
      const std::string parent = "/bodyset/" + body;
      g += frame_xml(Frame{frame, parent, v.position, R}, I10, pieces);
      if (v.shape == "capsule") {
        // OpenSim 4 has no capsule: its caps are two spheres at the cylinder's ends
        for (int end : {-1, 1}) {
          const std::string cap = frame + (end < 0 ? "_cap_low" : "_cap_high");
          g += frame_xml(Frame{cap, parent, v.position + 0.5 * end * v.size.z() * v.R.col(2), Matrix3d::Identity()}, I10,
                         piece("Sphere", cap + "_sphere", I16 + "<radius>" + num(v.size.x()) + "</radius>\n"));
        }
      }
    }
    return g;
  };
  auto body_xml = [&](const std::string& name, double mass, const Vector3d& inertia, const std::string& geometry) {
    bodies += I6 + "<Body name=\"" + xml_escape(name) + "\">\n" + I8 + "<mass>" + num(mass) + "</mass>\n" + I8 + "<mass_center>0 0 0</mass_center>\n" + I8 +
              "<inertia>" + vec(inertia) + " 0 0 0</inertia>\n" + I8 + "<attached_geometry />\n";
    if (!geometry.empty()) bodies += I8 + "<components>\n" + geometry + I8 + "</components>\n";
    bodies += I6 + "</Body>\n";
  };
  for (size_t k = 0; k < nb; ++k) body_xml(t.names[k], t.mass[k], t.inertia[k], geometry_xml(t.names[k], t.visuals[k]));

  auto path_of = [&](int b) { return b < 0 ? std::string("/ground") : "/bodyset/" + t.names[static_cast<size_t>(b)]; };
  auto pose_of = [&](int b) { return b < 0 ? Pose() : t.poses[static_cast<size_t>(b)]; };
  // a frame at global point P with the axes of frame `axes` (global rotation), on body b
  auto frame_at = [&](const std::string& name, int b, const Vector3d& P, const Matrix3d& axes) {
    const Pose p = pose_of(b);
    return Frame{name, path_of(b), p.A().transpose() * (P - p.r), p.A().transpose() * axes};
  };
  // a joint: its type, the two frames, its coordinates and its spatial transform
  auto joint_xml = [&](const std::string& type, const std::string& name, const Frame& fp, const Frame& fc,
                       const std::vector<Coordinate>& coords, const std::string& transform) {
    joints += I6 + "<" + type + " name=\"" + xml_escape(name) + "\">\n" + I8 + "<socket_parent_frame>" + xml_escape(fp.name) + "</socket_parent_frame>\n" + I8 +
              "<socket_child_frame>" + xml_escape(fc.name) + "</socket_child_frame>\n";
    if (!coords.empty()) {
      joints += I8 + "<coordinates>\n";
      for (const Coordinate& c : coords) joints += coordinate_xml(c, I10);
      joints += I8 + "</coordinates>\n";
    }
    joints += I8 + "<frames>\n" + frame_xml(fp, I10) + frame_xml(fc, I10) + I8 + "</frames>\n" + transform + I6 + "</" + type + ">\n";
  };
  // a custom joint of rotations about `axes` (global) through P between parent p and child c,
  // the parent's frame axes those of body p
  auto rotations = [&](const std::string& name, int p, int c, const Vector3d& P, const std::vector<Vector3d>& axes_global,
                       std::vector<Coordinate> coords) {
    const Matrix3d Ap = pose_of(p).A();
    const Frame fp = frame_at(name + "_" + (p < 0 ? std::string("ground") : t.names[static_cast<size_t>(p)]) + "_offset", p, P, Ap);
    const Frame fc = frame_at(name + "_" + t.names[static_cast<size_t>(c)] + "_offset", c, P, Ap);
    std::vector<Vector3d> local;
    for (const Vector3d& a : axes_global) local.push_back(Ap.transpose() * a);
    const std::vector<Vector3d> all = complete_axes(local);
    std::string tr = I8 + "<SpatialTransform>\n";
    for (size_t r = 0; r < 3; ++r) tr += axis_xml("rotation" + std::to_string(r + 1), all[r], r < coords.size() ? coords[r].name : "", I10);
    const Vector3d units[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
    for (size_t r = 0; r < 3; ++r) tr += axis_xml("translation" + std::to_string(r + 1), units[r], "", I10);
    tr += I8 + "</SpatialTransform>\n";
    joint_xml("CustomJoint", name, fp, fc, coords, tr);
  };

  std::vector<std::string> carried;  // joints whose visuals are on a link body
  const auto children = t.children();
  std::function<void(int)> visit = [&](int k) {
    const size_t uk = static_cast<size_t>(k);
    const int p = t.parent[uk];
    const std::vector<TreeJoint> js = t.joints_of(k);
    const std::vector<double> rates = t.rates_of(k);
    if (t.free_body[uk]) {
      // six coordinates: three rotations (X, Y, Z body-fixed from the ground's axes), three translations
      const Vector3d a = xyz_angles(t.poses[uk].A());
      const Vector3d wl = t.poses[uk].A().transpose() * t.omega[uk];
      std::vector<Coordinate> c = {{t.names[uk] + "_rx", a.x(), 0.0, true}, {t.names[uk] + "_ry", a.y(), 0.0, true},
                                   {t.names[uk] + "_rz", a.z(), 0.0, true}, {t.names[uk] + "_tx", t.poses[uk].r.x(), t.vel[uk].x(), false},
                                   {t.names[uk] + "_ty", t.poses[uk].r.y(), t.vel[uk].y(), false},
                                   {t.names[uk] + "_tz", t.poses[uk].r.z(), t.vel[uk].z(), false}};
      (void)wl;  // the rates of the X-Y-Z angles are not the body's angular velocity: left at 0 (docs/interop.md)
      out.notes.push_back("bodies/" + t.names[uk] + ": a free body; its initial angular velocity is not carried over");
      const Frame fg{t.names[uk] + "_ground_offset", "/ground", Vector3d::Zero(), Matrix3d::Identity()};
      const Frame fc{t.names[uk] + "_offset", path_of(k), Vector3d::Zero(), Matrix3d::Identity()};
      std::string tr = I8 + "<SpatialTransform>\n";
      const Vector3d units[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
      for (size_t r = 0; r < 3; ++r) tr += axis_xml("rotation" + std::to_string(r + 1), units[r], c[r].name, I10);
      for (size_t r = 0; r < 3; ++r) tr += axis_xml("translation" + std::to_string(r + 1), units[r], c[r + 3].name, I10);
      tr += I8 + "</SpatialTransform>\n";
      joint_xml("CustomJoint", t.names[uk] + "_free", fg, fc, c, tr);
    } else if (js.empty()) {
      // fixed to its parent (ground_fixed, or a locked revolute)
      const std::string name = t.edges[static_cast<size_t>(t.parent_edge[uk])].name;
      const Matrix3d Ap = pose_of(p).A();
      const Frame fp = frame_at(name + "_parent_offset", p, t.poses[uk].r, Ap);
      const Frame fc = frame_at(name + "_child_offset", k, t.poses[uk].r, Ap);
      joint_xml("WeldJoint", name, fp, fc, {}, "");
    } else if (js.size() == 1 && js[0].type == "ball") {
      const Vector3d wl = t.poses[uk].A().transpose() * (t.omega[uk] - (p >= 0 ? t.omega[static_cast<size_t>(p)] : Vector3d::Zero()));
      (void)wl;
      out.notes.push_back("joints/" + js[0].name + ": a ball joint as three X-Y-Z rotations; its initial rates are not carried over");
      const Matrix3d Ap = pose_of(p).A();
      rotations(js[0].name, p, k, js[0].anchor, {Ap.col(0), Ap.col(1), Ap.col(2)},
                {{js[0].name + "_x"}, {js[0].name + "_y"}, {js[0].name + "_z"}});
    } else if (js.size() == 2 && (js[1].anchor - js[0].anchor).norm() > 1e-12) {
      // the modified universal joint: a link body of negligible mass between its two hinges
      const Edge& edge = t.edges[static_cast<size_t>(t.parent_edge[uk])];
      const std::string link = edge.name + "_link";
      // the link's frame: at the first hinge's point with the parent's axes (its body is listed
      // after the model's bodies, so its path is /bodyset/<link>); the joint's visuals, from its
      // visual frame (io/joint_frame.h) into the link's
      const Matrix3d Ap = pose_of(p).A();
      std::vector<TreeVisual> link_visuals;
      if (const std::optional<Pose> F = t.joint_frame(edge))
        for (TreeVisual v : edge.visuals) {
          v.position = Ap.transpose() * (F->r + F->A() * v.position - js[0].anchor);
          v.R = Ap.transpose() * F->A() * v.R;
          link_visuals.push_back(v);
        }
      body_xml(link, link_mass, Vector3d::Constant(link_inertia), geometry_xml(link, link_visuals));
      if (!link_visuals.empty()) carried.push_back(edge.name);
      out.notes.push_back("bodies/" + link + ": the massless link as a body of " + num(link_mass) + " kg (an approximation)");
      const Frame fp1 = frame_at(js[0].name + "_parent_offset", p, js[0].anchor, Ap);
      const Frame fc1{js[0].name + "_link_offset", "/bodyset/" + link, Vector3d::Zero(), Matrix3d::Identity()};
      std::string tr1 = I8 + "<SpatialTransform>\n";
      const std::vector<Vector3d> ax1 = complete_axes({Ap.transpose() * js[0].axis});
      tr1 += axis_xml("rotation1", ax1[0], js[0].name, I10) + axis_xml("rotation2", ax1[1], "", I10) + axis_xml("rotation3", ax1[2], "", I10);
      const Vector3d units[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
      for (size_t r = 0; r < 3; ++r) tr1 += axis_xml("translation" + std::to_string(r + 1), units[r], "", I10);
      tr1 += I8 + "</SpatialTransform>\n";
      joint_xml("CustomJoint", js[0].name, fp1, fc1, {{js[0].name, 0.0, rates[0], true}}, tr1);
      // second hinge: from the link (frame at P_first, parent's axes) to the child
      const Frame fp2{js[1].name + "_link_offset", "/bodyset/" + link, Ap.transpose() * (js[1].anchor - js[0].anchor), Matrix3d::Identity()};
      const Frame fc2 = frame_at(js[1].name + "_child_offset", k, js[1].anchor, Ap);
      std::string tr2 = I8 + "<SpatialTransform>\n";
      const std::vector<Vector3d> ax2 = complete_axes({Ap.transpose() * js[1].axis});
      tr2 += axis_xml("rotation1", ax2[0], js[1].name, I10) + axis_xml("rotation2", ax2[1], "", I10) + axis_xml("rotation3", ax2[2], "", I10);
      for (size_t r = 0; r < 3; ++r) tr2 += axis_xml("translation" + std::to_string(r + 1), units[r], "", I10);
      tr2 += I8 + "</SpatialTransform>\n";
      joint_xml("CustomJoint", js[1].name, fp2, fc2, {{js[1].name, 0.0, rates[1], true}}, tr2);
    } else if (js.size() == 1 && js[0].type == "slide") {
      // a slide: a custom joint of three constant rotations and a translation along the axis
      const Matrix3d Ap = pose_of(p).A();
      const Frame fp = frame_at(js[0].name + "_parent_offset", p, js[0].anchor, Ap);
      const Frame fc = frame_at(js[0].name + "_child_offset", k, js[0].anchor, Ap);
      const Vector3d units[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
      std::string tr = I8 + "<SpatialTransform>\n";
      for (size_t r = 0; r < 3; ++r) tr += axis_xml("rotation" + std::to_string(r + 1), units[r], "", I10);
      const std::vector<Vector3d> ax = complete_axes({Ap.transpose() * js[0].axis});
      for (size_t r = 0; r < 3; ++r) tr += axis_xml("translation" + std::to_string(r + 1), ax[r], r == 0 ? js[0].name : "", I10);
      tr += I8 + "</SpatialTransform>\n";
      joint_xml("CustomJoint", js[0].name, fp, fc, {{js[0].name, 0.0, rates.empty() ? 0.0 : rates[0], false}}, tr);
    } else {
      // hinges through one point: one custom joint, its rotations body-fixed in order
      std::vector<Vector3d> axes;
      std::vector<Coordinate> coords;
      for (size_t h = 0; h < js.size(); ++h) {
        axes.push_back(js[h].axis);
        coords.push_back({js[h].name, 0.0, h < rates.size() ? rates[h] : 0.0, true});
      }
      std::string name = t.edges[static_cast<size_t>(t.parent_edge[uk])].name;
      rotations(name, p, k, js[0].anchor, axes, coords);
    }
    for (int c : children[uk]) visit(c);
  };
  for (int c : children[nb]) visit(c);
  for (const Edge& e : t.edges)
    if (!e.visuals.empty() && std::find(carried.begin(), carried.end(), e.name) == carried.end())
      out.notes.push_back("joints/" + e.name + ": its visuals move with the joint's own frame, which is no body of the OpenSim model: left out");

  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n";
  x += "<!-- written by talus export osim from " + xml_escape(doc_file) + " (docs/interop.md) -->\n";
  x += "<OpenSimDocument Version=\"40000\">\n";
  x += "  <Model name=\"" + xml_escape(t.name) + "\">\n";
  x += "    <credits>talus export osim</credits>\n";
  x += "    <gravity>" + vec(t.gravity) + "</gravity>\n";
  x += "    <length_units>meters</length_units>\n    <force_units>N</force_units>\n";
  x += "    <BodySet name=\"bodyset\">\n      <objects>\n" + bodies + "      </objects>\n    </BodySet>\n";
  x += "    <JointSet name=\"jointset\">\n      <objects>\n" + joints + "      </objects>\n    </JointSet>\n";
  x += "  </Model>\n</OpenSimDocument>\n";
  out.text = std::move(x);
  return out;
}

}  // namespace talus::interop
