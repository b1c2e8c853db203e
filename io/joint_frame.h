// The frame a joint's visuals move with (docs/LAYOUT.md "model.json"): its origin at the joint's
// first point attachment, x along its first axis attachment, y its second axis made perpendicular
// to the first (any perpendicular where the two are parallel), z = x × y. One rule for the model
// loader, the renderer and the exporters.
#pragma once
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace talus::io {

inline Eigen::Matrix3d joint_frame_axes(const Eigen::Vector3d& first_axis, const Eigen::Vector3d& second_axis) {
  const Eigen::Vector3d a = first_axis.normalized();
  Eigen::Vector3d b = second_axis - second_axis.dot(a) * a;
  b = b.norm() > 1e-9 ? Eigen::Vector3d(b.normalized()) : Eigen::Vector3d(a.unitOrthogonal());
  Eigen::Matrix3d F;
  F.col(0) = a;
  F.col(1) = b;
  F.col(2) = a.cross(b);
  return F;
}

// a joint's frame from its attachments in their order, each (is an axis, its global point or
// axis): the first point and the first two axes; nullopt for a joint without them
struct JointFrame {
  Eigen::Vector3d origin;
  Eigen::Matrix3d axes;
};
inline std::optional<JointFrame> joint_frame(const std::vector<std::pair<bool, Eigen::Vector3d>>& attachments) {
  const Eigen::Vector3d *o = nullptr, *a1 = nullptr, *a2 = nullptr;
  for (const auto& [axis, v] : attachments) {
    if (!axis && !o) o = &v;
    else if (axis && !a1) a1 = &v;
    else if (axis && !a2) a2 = &v;
  }
  if (!o || !a1 || !a2) return std::nullopt;
  return JointFrame{*o, joint_frame_axes(*a1, *a2)};
}

}  // namespace talus::io
