// Model files: any rigid-body system made of the core's parts, described in JSON (see
// experiments/models/foot_leg.json and README "Model file"). build_model validates the whole
// description, collecting every error, and builds a core::System plus the resolved model
// (global points and axes at the initial configuration) that is written as model.json.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/gravity.h"
#include "core/joint_damper.h"
#include "core/rom_cone.h"
#include "core/system.h"
#include "core/universal_joint.h"
#include "runner/json_reader.h"

namespace talus::runner {

struct Model {
  std::unique_ptr<core::System> system;
  json resolved;                         // written as <case>/model.json
  int observe = 0;                       // body whose centre of mass the time series follows
  const core::RomCone* cone = nullptr;   // the first rom_cone (its angles are reported even when off)
  const core::JointDamper* damper = nullptr;
  const core::Gravity* gravity = nullptr;
  struct AxisJoint {
    std::string name;
    core::UniversalGeometry g;
  };
  std::vector<AxisJoint> axis_joints;    // universal and modified universal joints (poses.csv)
};

// unit axis from [x,y,z] or {"along": "x", "tilt_deg": {"y": a, "z": b}} (projection angles, SPEC §2)
std::optional<Eigen::Vector3d> read_axis(ObjectReader& r, const std::string& key);

// `doc` gives positions for messages; `model` is the (possibly overridden) model object
std::optional<Model> build_model(const io::JsonDoc& doc, const json& model, Errors& errors);

}  // namespace talus::runner
