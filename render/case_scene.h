// One case of a run folder made into Frames: its model (with its visuals), poses and, when the
// time series has them, an element's latitude/longitude for the overlay. Everything is read
// through io/run_folder.h.
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/gl_renderer.h"
#include "render/scene.h"
#include "render/settings.h"

namespace talus::render {

// the meshes of a run, each loaded (and validated) once and uploaded to one renderer
class MeshCache {
 public:
  explicit MeshCache(Renderer& r) : r_(r) {}
  struct Entry {
    int id = 0;
    Vec3 lo, hi;  // bounding box in file coordinates
    std::shared_ptr<const std::vector<float>> positions;  // the vertices (x, y, z), for the lowest point
  };
  const Entry& get(const std::string& file);  // MeshError naming the file

 private:
  Renderer& r_;
  std::map<std::string, Entry> entries_;
};

// the visuals drawn of a model, bodies first (a body without any as its solid ellipsoid of equal
// inertia, in a palette colour), then joints: owner >= 0 a body, < 0 joint -owner-1
struct OwnedVisual {
  int owner = 0;
  Visual visual;
};
std::vector<OwnedVisual> drawn_visuals(const Model& model);

// a time for a label: three decimals without trailing zeros beyond the first ("0.25", "1.0", "0.125")
std::string time_label(double t);

class CaseScene {
 public:
  // run_dir/case_dir holds model.json and poses.csv (timeseries.csv optional: latitude/longitude overlay)
  CaseScene(MeshCache& meshes, const std::filesystem::path& run_dir, const std::string& case_dir, std::string label,
            const RenderSettings& settings);
  // the box holding every body's and joint's drawn geometry over the whole motion (all rows of poses.csv)
  std::pair<Vec3, Vec3> motion_bounds() const { return bounds_; }
  // the lowest point of the drawn geometry over the motion (every visual's vertices or exact shape, at
  // up to 400 instants and the last): where the floor goes unless its z_m is given
  double lowest_point_z() const { return lowest_; }
  // the camera at time t: a view framing motion_bounds(), a fixed one, or an orbit around a body
  Camera camera(const CameraSpec& spec, double t, double aspect) const;
  Frame frame(double t, const Camera& cam, bool overlay, bool trail) const;
  // the ghosted strip: every pose of `times` in one frame, earlier ones lighter
  Frame strip(const std::vector<double>& times, const Camera& cam, bool overlay, bool trail) const;
  // one panel of a strip: the frame at t with its time as a label at the top (when `label`), and
  // the legend, scale bar and triad the settings ask for (when `annotate`: the first panel)
  Frame panel(double t, const Camera& cam, bool label, bool trail, bool annotate) const;
  const Model& model() const { return model_; }
  const Poses& poses() const { return poses_; }
  Vec3 com(double t, const std::string& body) const;  // a body's centre of mass at t
  // white on black: the visuals of one body, or of every body and joint ("*")
  Frame silhouette(double t, const Camera& cam, const std::string& body) const;

 private:
  // one visual of a body (owner >= 0) or of a joint (owner < 0: joint -owner-1), resolved
  struct Item {
    int owner = 0;
    Visual visual;
    Mat4 local = Mat4::Identity();
    int mesh = -1;        // renderer id
    std::shared_ptr<const std::vector<float>> positions;  // a mesh's vertices
    Vec3 lo, hi;          // bounds of its unit geometry
    Vec4 colour;
  };
  std::optional<Mat4> owner_frame(const Item& it, const Pose& pose) const;
  double lowest_z(const Item& it, const Mat4& M) const;  // of the visual drawn with M (its vertices, or its exact shape)
  void add_item(Frame& f, const Item& it, const Mat4& G, const Vec4& colour) const;
  void add_visuals(Frame& f, const Pose& pose, double tint, const Pose* drawn) const;
  void add_markers(Frame& f, const Pose& pose) const;
  // each force element with points (model.json "attachments"), coloured by its force at t on the
  // ramp of force_colour up to the case's largest |force|: a spring as a thin cylinder between its
  // two ends, a body load as an arrow from its point along its force, as long as that is large
  void add_forces(Frame& f, const Pose& pose, double t) const;
  // the world positions of a drawn force element's points at a pose
  std::vector<Vec3> force_points(size_t k, const Pose& pose) const;
  double force_at(size_t k, double t) const;  // its time series' force at t (linear between rows), N
  void add_static(Frame& f) const;
  void add_trail(Frame& f, double t) const;
  void add_annotations(Frame& f, bool trail) const;  // legend, scale bar, triad (as the settings say)

  std::string label_;
  Model model_;
  Poses poses_;
  std::vector<Item> items_;
  std::vector<double> ts_t_, ts_lat_, ts_lon_;
  // the force elements drawn (those with points): model.json's, with their <name>.force_N series
  struct ForceItem {
    size_t element = 0;                       // index in model_.forces
    std::vector<std::pair<int, Vec3>> points;  // body index, point in its frame
    std::vector<double> force;                // at force_t_ (empty: no series, drawn grey)
    Vec3 direction = Vec3::Zero();            // a body load's force direction (unit, global); 0: a line
  };
  std::vector<ForceItem> force_items_;
  std::vector<double> force_t_;
  double force_max_ = 0;  // the largest |force| of the drawn elements over the case, N
  int observe_ = -1;
  std::vector<Vec3> track_;
  std::pair<Vec3, Vec3> bounds_;
  double lowest_ = 0;        // the lowest point of the drawn geometry over the motion (the floor's height)
  std::vector<Vec3> cloud_;  // points on the drawn geometry over the motion (framing)
  FloorSpec floor_;
  double marker_ = 0.004;
  bool legend_ = true, scale_bar_ = true, triad_ = true;
};

}  // namespace talus::render
