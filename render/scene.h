// The abstract scene, free of GL: the model and its poses from a run folder, mesh placement
// (assets/meshes/placement.json), cameras, and a Frame listing what to draw. gl_renderer draws it.
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "render/mesh.h"

namespace talus::render {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

// rotation matrix of Euler parameters p = (e0, e): A = (e0² - eᵀe) I + 2 e eᵀ + 2 e0 ẽ (docs/equations.md, "Conventions")
Mat3 euler_to_A(const Vec4& p);
// F = [a b c], a = sj, b = normalize(si - (si·a) a), c = a × b
Mat3 link_frame(const Vec3& sj, const Vec3& si);

struct ModelBody {
  std::string name;
  Vec3 r0;  // centre of mass at t = 0
  Vec4 p0;  // Euler parameters at t = 0
  double mass = 0;              // kg (0 when model.json lacks it)
  Vec3 inertia = Vec3::Zero();  // principal moments, kg·m²
};
// semi-axes of the solid ellipsoid of the body's mass and principal inertia (MuJoCo's default
// geometry): I_x = m (b² + c²) / 5 ..., so a² = 5 (I_y + I_z - I_x) / 2m; a floor of 1 % of the
// largest keeps a flat body visible
Vec3 equal_inertia_ellipsoid(double mass, const Vec3& inertia);
struct ModelJoint {
  std::string name, type, body_i, body_j;
  std::optional<Vec3> point, point_i, point_j, axis_i, axis_j;  // global at t = 0
  double link_length = 0;
};
struct Model {
  std::vector<ModelBody> bodies;
  std::vector<ModelJoint> joints;
  std::string observe;  // model.json "observe"
  int body(const std::string& name) const;  // index or -1
  const ModelJoint* joint(const std::string& name) const;
};
Model parse_model(const nlohmann::json& j, const std::string& file);  // ConfigError

// One instant of poses.csv.
struct BodyPose {
  Vec3 r;
  Vec4 p;
};
struct JointPose {
  Vec3 Pj, Pi, sj, si;
  bool axes = true;  // false: a joint with points only (spherical); sj, si are then zero
};
struct Pose {
  double t = 0;
  std::vector<BodyPose> bodies;              // model order
  std::map<std::string, JointPose> joints;   // every joint with attachment points (poses.csv <joint>.Pj..)
};

// poses.csv: dense solution sampled at report instants; at(t) interpolates linearly (positions,
// axes renormalized) and by normalized lerp (Euler parameters, sign-aligned).
class Poses {
 public:
  static Poses load(const std::filesystem::path& csv, const Model& model);
  Pose at(double t) const;
  double t_begin() const { return t_.front(); }
  double t_end() const { return t_.back(); }
  const std::vector<double>& times() const { return t_; }
  std::vector<Vec3> body_track(int body) const;  // the body's centre of mass at every row

 private:
  std::vector<double> t_;
  std::vector<std::vector<double>> rows_;
  std::vector<int> body_col_;  // first column (x) of each body
  std::map<std::string, std::array<int, 4>> joint_col_;  // first columns of Pj, Pi, sj, si (-1: absent)
};

// Placement data: which mesh follows what, and where it sits at t = 0.
struct MeshPlacement {
  std::string name;            // e.g. "tibia"
  std::filesystem::path file;  // resolved
  std::string follows;         // "body:<name>" or "link:<joint>"
  std::string anchor;          // "origin", "body:<name>", "joint:<name>" (point/point_j), "joint:<name>.i"
  Vec3 anchor_m = Vec3::Zero();  // used when anchor == "origin"
  Vec3 offset_m = Vec3::Zero();
  Vec3 scale = Vec3::Ones();   // in our axes, after the rotation
  Vec4 colour{0.8, 0.8, 0.8, 1.0};
};
struct Placement {
  Mat3 rotation = Mat3::Identity();  // mesh frame -> ours
  std::vector<MeshPlacement> meshes;
};
Placement load_placement(const std::filesystem::path& file);  // ConfigError naming file and JSON path

// A mesh's affine map from file coordinates to global coordinates at t = 0.
Mat4 initial_mesh_transform(const Placement& pl, const MeshPlacement& m, const Model& model, const std::string& model_file);
// Rigid map of global t = 0 positions to their positions at `pose`, for whatever `follows` names.
Mat4 follow_transform(const std::string& follows, const Model& model, const Pose& pose0, const Pose& pose);

struct Camera {
  Vec3 eye, target, up;
  double fov_y_deg = 30;
};
extern const std::array<const char*, 4> kCameraNames;  // sagittal, frontal, transverse, oblique
Camera named_camera(const std::string& name);  // ConfigError for an unknown name
// the named view direction, aimed at the centre of the box [lo, hi] from the distance at which the
// box's bounding sphere fills the view (any model; the paper's meshes use named_camera)
Camera framing_camera(const std::string& name, const Vec3& lo, const Vec3& hi, double aspect);
Mat4 view_matrix(const Camera& c);
Mat4 projection_matrix(const Camera& c, double aspect);

// What one image shows.
struct DrawMesh {
  int mesh = 0;
  Mat4 model = Mat4::Identity();
  Vec4 colour;
};
enum class Prim { Sphere, Cylinder };
struct DrawPrim {
  Prim prim = Prim::Sphere;
  Mat4 model = Mat4::Identity();  // unit sphere / unit cylinder (radius 1, z from 0 to 1)
  Vec4 colour;
  bool on_top = false;            // drawn without depth test (centre-of-mass markers)
};
struct DrawLines {
  std::vector<Vec3> points;
  Vec4 colour;
  bool strip = false;  // else pairs
  bool on_top = false; // drawn after the bones without depth test (trails)
  double width_px = 1;  // at 720 rows; scaled with the image height
};
struct Frame {
  Camera camera;
  Vec4 background{1, 1, 1, 1};
  std::vector<DrawMesh> meshes;
  std::vector<DrawPrim> prims;
  std::vector<DrawLines> lines;
  std::vector<std::string> overlay;  // text lines, top left (empty = no overlay)
  bool flat_ids = false;             // unlit, one flat colour per mesh (tests: silhouettes)
};

Mat4 cylinder_between(const Vec3& a, const Vec3& b, double radius);
Mat4 sphere_at(const Vec3& c, double radius);

}  // namespace talus::render
