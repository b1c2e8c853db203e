// The frame a joint's visuals move with (docs/LAYOUT.md "model.json"): its origin at the joint's
// first point attachment, x along its first axis attachment, y its second axis made perpendicular
// to the first (any perpendicular where the two are parallel), z = x × y. One rule for the model
// loader, the renderer and the exporters.
#pragma once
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

}  // namespace talus::io
