// A rigid body: centre of mass r and Euler parameters p at the initial configuration,
// mass and principal inertia in its body frame ξηζ (docs/equations.md, "Conventions").
#pragma once
#include <string>

#include "core/math.h"

namespace talus::core {

struct Body {
  std::string name;
  double mass = 0.0;           // kg
  Vec3 inertia = Vec3::Zero();  // principal moments I_ξξ, I_ηη, I_ζζ (kg·m²)
  Vec3 r0 = Vec3::Zero();       // initial centre of mass (m, global)
  Vec4 p0 = Vec4(1, 0, 0, 0);   // initial Euler parameters
  Vec3 v0 = Vec3::Zero();       // initial velocity of the centre of mass (m/s)
  Vec3 w0 = Vec3::Zero();       // initial angular velocity (rad/s, global)
};

// the pose and velocity of one body at one instant, with its rotation matrix
struct BodyState {
  Vec3 r;   // centre of mass
  Vec4 p;   // Euler parameters, normalized
  Mat3 A;   // rotation body -> global
  Vec3 rd;  // ṙ
  Vec3 w;   // ω, global
  // global position of a body-fixed point given in body coordinates
  Vec3 point(const Vec3& s_local) const { return r + A * s_local; }
};

}  // namespace talus::core
