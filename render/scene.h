// The abstract scene, free of GL: the model and its poses from a run folder (read through
// io/run_folder.h), where its visuals sit, cameras, and a Frame listing what to draw. gl_renderer draws it.
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "io/run_folder.h"
#include "render/mesh.h"

namespace talus::render {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

// rotation matrix of Euler parameters p = (e0, e): A = (e0² - eᵀe) I + 2 e eᵀ + 2 e0 ẽ (docs/equations.md, "Conventions")
Mat3 euler_to_A(const Vec4& p);

using Model = io::run_folder::CaseModel;  // a case's model.json (io/run_folder.h)
using Visual = io::run_folder::Visual;
inline Vec3 v3(const io::run_folder::V3& a) { return Vec3(a[0], a[1], a[2]); }

// semi-axes of the solid ellipsoid of the body's mass and principal inertia (MuJoCo's default
// geometry): I_x = m (b² + c²) / 5 ..., so a² = 5 (I_y + I_z - I_x) / 2m; a floor of 1 % of the
// largest keeps a flat body visible
Vec3 equal_inertia_ellipsoid(double mass, const Vec3& inertia);

// One instant of poses.csv.
struct BodyPose {
  Vec3 r;
  Vec4 p;
};
struct Pose {
  double t = 0;
  std::vector<BodyPose> bodies;                // model order
  std::vector<std::vector<Vec3>> attachments;  // per joint (model order), per attachment (model.json order)
};

// poses.csv: dense solution sampled at report instants; at(t) interpolates linearly (points,
// axes renormalized) and by normalized lerp (Euler parameters, sign-aligned).
class Poses {
 public:
  Poses() = default;
  explicit Poses(io::run_folder::PosesTable table, const Model& model);
  Pose at(double t) const;
  double t_begin() const { return t_.front(); }
  double t_end() const { return t_.back(); }
  const std::vector<double>& times() const { return t_; }
  std::vector<Vec3> body_track(int body) const;  // the body's centre of mass at every row

 private:
  std::vector<double> t_;
  std::vector<std::vector<double>> rows_;
  std::vector<int> body_col_;                  // first column (x) of each body
  std::vector<std::vector<int>> att_col_;      // per joint, per attachment
  std::vector<std::vector<bool>> att_axis_;    // an axis (renormalized) or a point
};

// where a visual's unit geometry (mesh file coordinates, or the unit sphere / cylinder / cube)
// sits in the frame it moves with: [R diag(scale), position], the shapes' sizes folded into scale
Mat4 visual_local(const Visual& v);
// the frame of a joint's first point and first two axes attachments at a pose (rigid; for its
// visuals), or nullopt when it has none
std::optional<Mat4> joint_frame(const io::run_folder::ModelJoint& j, const std::vector<Vec3>& attachments);
Mat4 body_frame(const BodyPose& b);

struct Camera {
  Vec3 eye, target, up;
  double fov_y_deg = 30;
};
extern const std::array<const char*, 4> kCameraNames;  // sagittal, frontal, transverse, oblique
// the named view direction (eye - target, unit) and up vector; ConfigError for an unknown name
std::pair<Vec3, Vec3> view_direction(const std::string& name);
// a view direction aimed at the centre of the box [lo, hi] from the nearest distance at which all
// of the box is in view with a margin
Camera framing_camera(const Vec3& back, const Vec3& up, double fov_y_deg, const Vec3& lo, const Vec3& hi, double aspect);
Camera framing_camera(const std::string& name, const Vec3& lo, const Vec3& hi, double aspect);
// the same for a cloud of points (the drawn geometry over the motion): a tighter frame than its box
Camera framing_camera(const Vec3& back, const Vec3& up, double fov_y_deg, const std::vector<Vec3>& points, double aspect);
Mat4 view_matrix(const Camera& c);
Mat4 projection_matrix(const Camera& c, double aspect);

// What one image shows.
struct DrawMesh {
  int mesh = 0;
  Mat4 model = Mat4::Identity();
  Vec4 colour;
};
enum class Prim { Sphere, Cylinder, Box };
struct DrawPrim {
  Prim prim = Prim::Sphere;
  Mat4 model = Mat4::Identity();  // unit sphere / unit cylinder (radius 1, z from 0 to 1) / cube [-1, 1]³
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
// a line of text placed in the image: (x, y) a fraction of its width and height, the text's
// anchor there (0 left/top, 0.5 centre, 1 right/bottom), size in px at 720 rows (scaled with the
// image height, drawn at that size: sharp at any resolution)
struct Text {
  std::string text;
  double x = 0, y = 0, anchor_x = 0, anchor_y = 0;
  double size_px = 22;
  Vec4 colour{0.08, 0.08, 0.08, 1};
};
// an entry of a frame's legend: a swatch of the colour drawn as what it shows, then its label
// Ramp: the force colour ramp (force_colour) from its 0 end to its 1 end, left to right
enum class Swatch { Line, Bar, Dot, Ramp };
struct LegendEntry {
  std::string label;
  Vec4 colour;
  Swatch swatch = Swatch::Bar;
};
struct Frame {
  Camera camera;
  Vec4 background{1, 1, 1, 1};
  std::vector<DrawMesh> meshes;
  std::vector<DrawPrim> prims;
  std::vector<DrawLines> lines;
  std::vector<DrawPrim> flat_prims;  // unlit (one flat colour), depth-tested, with prims: force elements
  std::vector<std::string> overlay;  // text lines in a box, top left (empty = no overlay)
  std::vector<Text> texts;           // text placed anywhere (a strip panel's time)
  std::vector<LegendEntry> legend;   // top right (empty = none)
  bool scale_bar = false;            // bottom left: a length at the camera target's depth
  bool triad = false;                // bottom right: the global axes x, y, z as the camera sees them
  bool flat_ids = false;             // unlit, one flat colour per mesh (tests: silhouettes)
};

// the image scale at the camera target's depth (px per m in an image of `height` rows) and the
// scale bar's length there: 1, 2 or 5 x 10^n m, the longest at most `max_px` long; its label ("5 cm")
double pixels_per_metre(const Camera& c, int height);
double scale_bar_m(double px_per_m, double max_px);
std::string length_label(double metres);

// the colour of a force element drawn at a force of `fraction` of the case's largest |force|
// (README "Renderer"): linear in RGB from blue (0, 64, 255)/255 at 0 (no force: a slack
// spring) to red (255, 0, 0)/255 at 1, the fraction clamped to [0, 1] (NaN: 0)
Vec4 force_colour(double fraction);

Mat4 cylinder_between(const Vec3& a, const Vec3& b, double radius);
Mat4 sphere_at(const Vec3& c, double radius);

}  // namespace talus::render
