// Helpers shared by the core tests: random states, motions along a constant velocity, the paper's model.
#pragma once
#include <random>

#include "core/math.h"
#include "core/state.h"
#include "core/system.h"

namespace talus::test {

using core::Mat3;
using core::Vec3;
using core::Vec4;

// a random rotation and velocity for each of nb bodies
inline void random_coordinates(int nb, std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  std::normal_distribution<double> n(0.0, 1.0);
  q.resize(7 * nb);
  v.resize(6 * nb);
  for (int k = 0; k < nb; ++k) {
    q.segment<3>(7 * k) = Vec3(n(rng), n(rng), n(rng)) * 0.2;
    Vec4 p(n(rng), n(rng), n(rng), n(rng));
    q.segment<4>(7 * k + 3) = p.normalized();
    v.segment<6>(6 * k) << n(rng), n(rng), n(rng), 2.0 * n(rng), 2.0 * n(rng), 2.0 * n(rng);
  }
}

// exp(ω̃ h) by Rodrigues' formula
inline Mat3 rotation_exp(const Vec3& w, double h) {
  const double th = w.norm() * h;
  if (th == 0.0) return Mat3::Identity();
  const Mat3 K = core::skew(w.normalized());
  return Mat3::Identity() + std::sin(th) * K + (1.0 - std::cos(th)) * K * K;
}

// the state reached from (q, v) after time h of motion with constant ṙ and constant global ω
inline core::State moved_state(int nb, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double h) {
  Eigen::VectorXd q2 = q;
  for (int k = 0; k < nb; ++k) {
    q2.segment<3>(7 * k) += h * v.segment<3>(6 * k);
    const Mat3 A = rotation_exp(v.segment<3>(6 * k + 3), h) * core::rotation_from_euler(q.segment<4>(7 * k + 3));
    q2.segment<4>(7 * k + 3) = core::euler_from_rotation(A);
  }
  core::State s;
  core::make_state(nb, q2.data(), v.data(), h, s);
  return s;
}

}  // namespace talus::test
