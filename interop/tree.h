// A talus model as a kinematic tree, for the formats of tools that need one (MJCF, OpenSim;
// docs/interop.md). The model is built as for a run (initial assembly included); the tree is found
// breadth-first from the world over the joints; each joint type maps through a registry entry
// (tree_joint_mappings) to the joints of the child body: hinges and balls with global anchors and
// axes at the initial configuration, in order from the parent. What has no mapping is listed.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/constraint.h"

namespace talus::interop {

// a body's initial pose: centre of mass, rotation body -> global
struct Pose {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d A() const { return q.toRotationMatrix(); }
};

// one joint of the child body: "hinge" (anchor, axis), "slide" (anchor, axis) or "ball" (anchor); global
struct TreeJoint {
  std::string name;  // the coordinate's name: the talus joint's, with "_j"/"_i" for the axis s_j/s_i of a universal joint
  std::string type;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
};

// a body's visual (a mesh file or a primitive), in the body's frame: a vertex v of the mesh file
// (or of the unit shape) lands at position + R (scale ⊙ v)
struct TreeVisual {
  std::string name;
  std::string mesh;   // absolute path; empty for a primitive
  std::string shape;  // box, sphere, capsule, cylinder, ellipsoid; empty for a mesh
  // box: edge lengths; sphere: (r, r, r); capsule, cylinder: (r, r, length of the cylinder); ellipsoid: semi-axes
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d colour = Eigen::Vector3d::Constant(0.8);
};

// a talus joint between two bodies (j = -1: the world)
struct Edge {
  std::string name, type;
  int i = -1, j = -1;
  std::map<std::string, core::Constraint::Attachment> at;  // attachments by name (Pi, Pj, si, sj)
  std::vector<core::Constraint::Attachment> ordered;        // the same, in the joint's order
  std::vector<TreeVisual> visuals;  // the joint's own visuals, in its frame (joint_frame)
};

// a linear point-to-point spring-damper without actuator force (core/spring_damper.h): MJCF carries
// it as a spatial tendon between two sites
struct TreeSpring {
  std::string name;
  int i = -1, j = -1;  // its bodies
  Eigen::Vector3d local_i = Eigen::Vector3d::Zero(), local_j = Eigen::Vector3d::Zero();  // its ends in their frames
  double rest_length = 0.0, stiffness = 0.0, damping = 0.0;
};

struct Tree {
  std::string name, observe;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  std::vector<std::string> names;
  std::vector<double> mass;
  std::vector<Eigen::Vector3d> inertia;  // principal moments in the body frame
  std::vector<Pose> poses;
  std::vector<Eigen::Vector3d> vel, omega;  // centre-of-mass velocity and angular velocity, global
  std::vector<Edge> edges;
  std::vector<int> parent;       // -1: the world
  std::vector<int> parent_edge;  // the edge joining a body to its parent; -1 for a free body
  std::vector<bool> free_body;   // reached from no joint to the world: a free joint
  std::vector<bool> welded;      // per edge: a revolute locked by a constant_angle (no joint)
  std::vector<size_t> loops;     // edges closing a loop (not in the tree)
  std::vector<std::string> unmapped;  // "joints/<name>: ..." and "forces/<name>: ..."
  std::vector<TreeSpring> springs;    // linear spring-dampers: each format carries them or lists them as unmapped
  std::vector<std::vector<TreeVisual>> visuals;  // per body, in its frame
  // what is carried over only approximately or not at all without changing the dynamics
  std::vector<std::string> notes;
  // the joints of body k's parent edge, in order from its parent (empty: fixed to it)
  std::vector<TreeJoint> joints_of(int k) const;
  // body k's rates of those joints from the relative angular velocity (least squares over the
  // hinge axes; a ball: the relative angular velocity in body k's frame; a slide: the relative
  // velocity along its axis)
  std::vector<double> rates_of(int k) const;
  Eigen::Vector3d point(const Edge& e, const std::string& attachment) const;
  Eigen::Vector3d axis(const Edge& e, const std::string& attachment) const;
  // the frame a joint's visuals move with, at the initial configuration (io/joint_frame.h): r its
  // origin, q its axes; nullopt for a joint without a point and two axes
  std::optional<Pose> joint_frame(const Edge& e) const;
  std::vector<std::vector<int>> children() const;  // index size(): the world's
  // the mass and principal moment of a body standing for a massless link (a frame between two
  // hinges), where a format needs a body there: 1e-9 of the lightest body's, far below every body
  double link_mass() const;
  double link_inertia() const;
};

// `format` names the target in messages ("MJCF", "OpenSim"); ConfigError when the model does not
// build. Mesh files of visuals are found relative to the folder of `doc_file` (absolute ones as
// they are), as when talus runs the model.
Tree build_tree(const nlohmann::json& model, const std::string& doc_file, const std::string& format);

// the registry of joint mappings: what each talus joint type becomes in a tree
struct TreeJointMapping {
  std::string type;  // the talus joint type
  std::string doc;   // what it becomes
};
const std::vector<TreeJointMapping>& tree_joint_mappings();

}  // namespace talus::interop
