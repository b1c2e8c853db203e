// The range-of-motion cone and the joint damper (docs/equations.md): angles of known orientations,
// σ_max between knots and across the 360° wrap, the moment law's continuity, its direction
// (it always pushes back), the action-reaction pair, its potential, and the damper's power.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/joint_damper.h"
#include "core/rom_cone.h"
#include "test_support.h"

namespace talus::test {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDsigma = 11.5 * kDeg;
constexpr double kMp = 226.0;

// body 0 = moving (foot), body 1 = reference (leg); the paper's frames (all bodies start unrotated)
core::RomCone paper_cone(bool active = true) {
  return core::RomCone(0, 1, Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3(1, 0, 0),
                       {{0.0, 35 * kDeg}, {90 * kDeg, 35 * kDeg}, {180 * kDeg, 20 * kDeg}, {270 * kDeg, 25 * kDeg}},
                       kDsigma, kMp, active);
}

core::State pose(const Mat3& A_moving, const Vec3& w_moving = Vec3::Zero(), const Mat3& A_ref = Mat3::Identity(),
                 const Vec3& w_ref = Vec3::Zero()) {
  Eigen::VectorXd q(14), v(12);
  q.segment<3>(0).setZero();
  q.segment<4>(3) = core::euler_from_rotation(A_moving);
  q.segment<3>(7).setZero();
  q.segment<4>(10) = core::euler_from_rotation(A_ref);
  v << 0, 0, 0, w_moving, 0, 0, 0, w_ref;
  core::State s;
  core::make_state(2, q.data(), v.data(), 0.0, s);
  return s;
}

Mat3 rot(const Vec3& axis, double angle) { return rotation_exp(axis.normalized(), angle); }

TEST(RomCone, InitialPoseIsTheConeAxis) {
  const auto c = paper_cone().angles(pose(Mat3::Identity()));
  EXPECT_NEAR(c.sigma, 0.0, 1e-15);
  EXPECT_EQ(paper_cone().moment(pose(Mat3::Identity())), Vec3::Zero());
}

TEST(RomCone, RotationsAboutTheLegAxesGiveKnownAngles) {
  const auto cone = paper_cone();
  for (double a : {5.0, 20.0, 35.0, 60.0}) {
    // about +y by a: u_r = (cos a, 0, -sin a), toes down: plantarflexion, longitude 0
    auto c = cone.angles(pose(rot(Vec3::UnitY(), a * kDeg)));
    EXPECT_NEAR(c.sigma / kDeg, a, 1e-12);
    EXPECT_NEAR(c.psi / kDeg, 0.0, 1e-12);
    // about -y: toes up, dorsiflexion, longitude 180
    c = cone.angles(pose(rot(Vec3::UnitY(), -a * kDeg)));
    EXPECT_NEAR(c.sigma / kDeg, a, 1e-12);
    EXPECT_NEAR(c.psi / kDeg, 180.0, 1e-12);
    // about +z: u_r = (cos a, sin a, 0), toward +y = u_η, longitude 90
    c = cone.angles(pose(rot(Vec3::UnitZ(), a * kDeg)));
    EXPECT_NEAR(c.sigma / kDeg, a, 1e-12);
    EXPECT_NEAR(c.psi / kDeg, 90.0, 1e-12);
    // about -z: longitude 270
    c = cone.angles(pose(rot(Vec3::UnitZ(), -a * kDeg)));
    EXPECT_NEAR(c.sigma / kDeg, a, 1e-12);
    EXPECT_NEAR(c.psi / kDeg, 270.0, 1e-12);
  }
  // a rotated reference body carries the joint frame with it
  const Mat3 R = rot(Vec3(1, 2, 3), 0.7);
  const auto c = cone.angles(pose(R * rot(Vec3::UnitY(), 20 * kDeg), Vec3::Zero(), R));
  EXPECT_NEAR(c.sigma / kDeg, 20.0, 1e-12);
}

TEST(RomCone, SigmaMaxAtAndBetweenKnotsAndAcrossTheWrap) {
  const auto cone = paper_cone();
  EXPECT_NEAR(cone.sigma_max(0.0) / kDeg, 35.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(90 * kDeg) / kDeg, 35.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(180 * kDeg) / kDeg, 20.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(270 * kDeg) / kDeg, 25.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(45 * kDeg) / kDeg, 35.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(135 * kDeg) / kDeg, 27.5, 1e-12);
  EXPECT_NEAR(cone.sigma_max(225 * kDeg) / kDeg, 22.5, 1e-12);
  // the last segment wraps from (270°, 25°) to (360° = 0°, 35°)
  EXPECT_NEAR(cone.sigma_max(315 * kDeg) / kDeg, 30.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(359.999 * kDeg) / kDeg, 35.0, 1e-3);
  EXPECT_NEAR(cone.sigma_max(360 * kDeg) / kDeg, 35.0, 1e-12);
  EXPECT_NEAR(cone.sigma_max(-45 * kDeg) / kDeg, 30.0, 1e-12);
}

TEST(RomCone, MomentLawIsContinuousWithContinuousSlope) {
  const auto cone = paper_cone();
  const double e = 1e-9;
  EXPECT_EQ(cone.magnitude(0.0), 0.0);
  EXPECT_EQ(cone.magnitude(-0.1), 0.0);
  EXPECT_NEAR(cone.magnitude(e), 0.0, 1e-12);
  EXPECT_NEAR(cone.magnitude(kDsigma - e), kMp, 1e-6);
  EXPECT_EQ(cone.magnitude(kDsigma + e), kMp);
  EXPECT_NEAR(cone.magnitude(0.5 * kDsigma), 0.5 * kMp, 1e-12);
  // slopes: 0 on both sides of κ = 0 and of κ = Δσ
  const double h = 1e-7;
  EXPECT_NEAR((cone.magnitude(h) - cone.magnitude(0.0)) / h, 0.0, 1e-2);
  EXPECT_NEAR((cone.magnitude(kDsigma) - cone.magnitude(kDsigma - h)) / h, 0.0, 1e-2);
}

TEST(RomCone, ZeroInsideTheConeAndPushesBackOutside) {
  const auto cone = paper_cone();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int outside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // random direction of tilt and latitude up to 70°, random angular velocity
    const double psi = 2 * std::numbers::pi * u(rng), sigma = 70 * kDeg * u(rng);
    const Vec3 axis = (std::cos(psi) * Vec3(0, 0, -1) + std::sin(psi) * Vec3(0, 1, 0)).cross(Vec3(1, 0, 0));
    const Mat3 A = rot(-axis, sigma);  // tilts u_r = x toward the direction (cos ψ u_ξ + sin ψ u_η)
    const Vec3 w(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    const core::State s = pose(A, w);
    const auto c = cone.angles(s);
    const Vec3 m = cone.moment(s);
    if (c.kappa <= 0.0) {
      EXPECT_EQ(m, Vec3::Zero());
      continue;
    }
    ++outside;
    // σ̇ along the motion: the latitude grows when its rate is positive; then the power m·ω < 0
    const double h = 1e-7;
    const core::State s2 = pose(rotation_exp(w, h) * A, w);
    const double sigma_rate = (cone.angles(s2).sigma - c.sigma) / h;
    const double power = m.dot(w);
    if (sigma_rate > 1e-6) {
      EXPECT_LT(power, 0.0) << "kappa " << c.kappa;
    }
    // exact relation of this law: power = -|m| cos κ σ̇
    EXPECT_NEAR(power, -cone.magnitude(c.kappa) * std::cos(c.kappa) * sigma_rate, 1e-4 * std::max(1.0, std::abs(power)));
    // the moment turns u_r back toward the cone's axis: rotating by a small angle about m lowers σ
    const double dsig = cone.angles(pose(rotation_exp(m.normalized(), 1e-6) * A)).sigma - c.sigma;
    EXPECT_LT(dsig, 0.0);
  }
  EXPECT_GT(outside, 300);
}

TEST(RomCone, MomentPairSumsToZeroAndPotentialMatchesTheMoment) {
  const auto cone = paper_cone();
  const core::State s = pose(rot(Vec3::UnitY(), 40 * kDeg), Vec3(0, 1, 0));
  Eigen::VectorXd g = Eigen::VectorXd::Zero(12);
  cone.add_forces(s, g);
  EXPECT_GT(g.segment<3>(3).norm(), 0.0);
  EXPECT_LE((g.segment<3>(3) + g.segment<3>(9)).norm(), 1e-15);
  EXPECT_EQ(g.segment<3>(0), Vec3::Zero());
  // dU/dκ = |m| cos κ, the stored energy of the law above
  for (double k : {0.01, 0.1, 0.19, 0.2, 0.3}) {
    const double h = 1e-6;
    EXPECT_NEAR((cone.stored_energy(k + h) - cone.stored_energy(k - h)) / (2 * h), cone.magnitude(k) * std::cos(k), 1e-6);
  }
  // an inactive cone measures but applies nothing
  const auto off = paper_cone(false);
  g.setZero();
  off.add_forces(s, g);
  EXPECT_EQ(g.norm(), 0.0);
  EXPECT_NEAR(off.angles(s).sigma / kDeg, 40.0, 1e-12);
}

TEST(JointDamper, PairSumsToZeroAndPowerIsNeverPositive) {
  const core::JointDamper d(0, 1, 0.568);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const core::State s = pose(Mat3::Identity(), Vec3(n(rng), n(rng), n(rng)), Mat3::Identity(), Vec3(n(rng), n(rng), n(rng)));
    Eigen::VectorXd g = Eigen::VectorXd::Zero(12);
    d.add_forces(s, g);
    EXPECT_LE((g.segment<3>(3) + g.segment<3>(9)).norm(), 1e-14);
    const double power = g.segment<3>(3).dot(s[0].w) + g.segment<3>(9).dot(s[1].w);
    EXPECT_LE(power, 0.0);
    EXPECT_NEAR(power, d.dissipated_power(s), 1e-12);
  }
}

}  // namespace
}  // namespace talus::test
