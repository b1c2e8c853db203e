// One case of a run folder made into Frames: its model, poses, latitude/longitude, and meshes
// placed per assets/meshes/placement.json.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/gl_renderer.h"
#include "render/scene.h"

namespace talus::render {

// meshes loaded once and uploaded to one renderer, looked up by placement entry
struct MeshSet {
  Placement placement;
  std::vector<Mesh> meshes;  // placement order
  std::vector<int> ids;      // renderer ids, placement order
  static MeshSet load(const std::filesystem::path& placement_file, Renderer& r);  // MeshError / ConfigError
};

class CaseScene {
 public:
  // dir holds model.json and poses.csv (timeseries.csv optional: latitude/longitude overlay)
  // strict: the placement must fit the model (an explicit placement); else a placement that names
  // bodies or joints the model lacks is not used and every body is drawn as its equal-inertia ellipsoid
  CaseScene(const MeshSet& meshes, const std::filesystem::path& dir, std::string label, bool strict = true);
  bool uses_meshes() const { return use_meshes_; }
  // the box holding every body's drawn geometry over the whole motion (all rows of poses.csv)
  std::pair<Vec3, Vec3> motion_bounds() const;
  // the camera for a named view: the paper's fixed views with meshes, else framing motion_bounds()
  Camera camera(const std::string& name, double aspect) const;
  Frame frame(double t, const Camera& cam, bool overlay, bool trail) const;
  Frame strip(const std::vector<double>& times, const Camera& cam, bool overlay, bool trail) const;
  const Model& model() const { return model_; }
  const Poses& poses() const { return poses_; }
  Vec3 com(double t, const std::string& body) const;  // a body's centre of mass at t
  Frame silhouette(double t, const Camera& cam, const std::string& body) const;  // white on black: only the meshes that follow `body`

 private:
  void add_bones(Frame& f, const Pose& pose, double tint, const Pose* drawn) const;
  void add_markers(Frame& f, const Pose& pose) const;
  void add_static(Frame& f) const;
  void add_trail(Frame& f, double t) const;

  const MeshSet& meshes_;
  std::string label_;
  Model model_;
  Poses poses_;
  Pose pose0_;
  std::vector<Mat4> initial_;  // placement order
  std::vector<double> ts_t_, ts_lat_, ts_lon_;
  int observe_ = -1;
  bool use_meshes_ = true;
  std::vector<Vec3> semi_axes_;  // per body, the equal-inertia ellipsoid
  void add_ellipsoids(Frame& f, const Pose& pose, double tint, bool flat) const;
  std::vector<Vec3> track_;
};

}  // namespace talus::render
