// For every constraint type, at random configurations and velocities:
//   D v equals the central difference of Φ along the motion with velocity v, and
//   γ equals minus the central difference of D v along that motion (v̇ = 0 on it),
// so no misprint of the paper's Eqs. 29 and 32 (or any other) can survive.
#include <functional>
#include <memory>

#include <gtest/gtest.h>

#include "core/constant_angle.h"
#include "core/ground_fixed.h"
#include "core/modified_universal_joint.h"
#include "core/revolute_joint.h"
#include "core/spherical_joint.h"
#include "core/universal_joint.h"
#include "test_support.h"

namespace talus::test {
namespace {

constexpr double kStep = 1e-5;         // central-difference step (s)
constexpr double kTolJacobian = 1e-7;  // relative to |D v|: O(h²) truncation plus rounding
constexpr double kTolGamma = 1e-6;

// two bodies in an arbitrary initial configuration; constraints are built from it
std::vector<core::Body> two_bodies() {
  core::Body a, b;
  a.mass = 1.0; a.inertia = Vec3(0.1, 0.2, 0.3); a.r0 = Vec3(0.1, -0.2, 0.3); a.p0 = Vec4(0.9, 0.1, -0.3, 0.2).normalized();
  b.mass = 2.0; b.inertia = Vec3(0.3, 0.1, 0.2); b.r0 = Vec3(-0.1, 0.25, 0.05); b.p0 = Vec4(0.7, -0.2, 0.4, 0.5).normalized();
  return {a, b};
}

using Factory = std::function<std::unique_ptr<core::Constraint>(const std::vector<core::Body>&)>;

void check_derivatives(const Factory& make, const char* what) {
  const auto bodies = two_bodies();
  const auto c = make(bodies);
  const int m = c->rows(), nb = 2, nv = 12;
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q, v;
    random_coordinates(nb, rng, q, v);
    core::State s;
    core::make_state(nb, q.data(), v.data(), 0.0, s);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(m, nv);
    Eigen::VectorXd gamma(m), phi_p(m), phi_m(m);
    c->jacobian(s, D);
    c->gamma(s, gamma);
    const core::State sp = moved_state(nb, q, v, kStep), sm = moved_state(nb, q, v, -kStep);
    c->phi(sp, phi_p);
    c->phi(sm, phi_m);
    const Eigen::VectorXd Dv = D * v;
    const Eigen::VectorXd fd_phi = (phi_p - phi_m) / (2.0 * kStep);
    EXPECT_LE((Dv - fd_phi).norm(), kTolJacobian * std::max(1.0, Dv.norm())) << what << " trial " << trial << "\nD v = "
        << Dv.transpose() << "\nfd  = " << fd_phi.transpose();
    Eigen::MatrixXd Dp = Eigen::MatrixXd::Zero(m, nv), Dm = Eigen::MatrixXd::Zero(m, nv);
    c->jacobian(sp, Dp);
    c->jacobian(sm, Dm);
    const Eigen::VectorXd fd_gamma = -(Dp * v - Dm * v) / (2.0 * kStep);
    EXPECT_LE((gamma - fd_gamma).norm(), kTolGamma * std::max(1.0, gamma.norm())) << what << " trial " << trial
        << "\ngamma = " << gamma.transpose() << "\nfd    = " << fd_gamma.transpose();
  }
}

const Vec3 kP(0.02, 0.01, 0.15);
const Vec3 kAxisI = Vec3(0.78304, 0.28191, 0.55442).normalized();
const Vec3 kAxisJ = Vec3(0.10352, 0.98495, 0.13843).normalized();

TEST(Constraints, GroundFixedDerivatives) {
  check_derivatives([](const auto& b) { return std::make_unique<core::GroundFixed>(1, b[1]); }, "ground_fixed");
}
TEST(Constraints, SphericalDerivatives) {
  check_derivatives([](const auto& b) { return std::make_unique<core::SphericalJoint>(0, b[0], 1, b[1], kP); }, "spherical");
}
TEST(Constraints, RevoluteDerivatives) {
  check_derivatives([](const auto& b) { return std::make_unique<core::RevoluteJoint>(0, b[0], 1, b[1], kP, kAxisJ); }, "revolute");
}
TEST(Constraints, ConstantAngleDerivatives) {
  check_derivatives([](const auto& b) { return std::make_unique<core::ConstantAngle>(0, b[0], 1, b[1], kAxisI); }, "constant_angle");
}
TEST(Constraints, UniversalDerivatives) {
  check_derivatives([](const auto& b) { return std::make_unique<core::UniversalJoint>(0, b[0], 1, b[1], kP, kAxisI, kAxisJ); }, "universal");
}
TEST(Constraints, ModifiedUniversalDerivatives) {
  check_derivatives([](const auto& b) {
    return std::make_unique<core::ModifiedUniversalJoint>(0, b[0], 1, b[1], kP, kP + Vec3(0, 0, -0.0417), kAxisI, kAxisJ);
  }, "modified_universal");
}
TEST(Constraints, ModifiedUniversalWithZeroLinkIsClassical) {
  // l = 0 must use the classical equations (no division by |d| = 0) and agree with them exactly
  const auto b = two_bodies();
  core::ModifiedUniversalJoint m(0, b[0], 1, b[1], kP, kP, kAxisI, kAxisJ);
  core::UniversalJoint u(0, b[0], 1, b[1], kP, kAxisI, kAxisJ);
  EXPECT_TRUE(m.uses_classical());
  std::mt19937 rng(7);
  Eigen::VectorXd q, v;
  random_coordinates(2, rng, q, v);
  core::State s;
  core::make_state(2, q.data(), v.data(), 0.0, s);
  Eigen::VectorXd p1(4), p2(4), g1(4), g2(4);
  Eigen::MatrixXd D1 = Eigen::MatrixXd::Zero(4, 12), D2 = Eigen::MatrixXd::Zero(4, 12);
  m.phi(s, p1); u.phi(s, p2); m.gamma(s, g1); u.gamma(s, g2); m.jacobian(s, D1); u.jacobian(s, D2);
  EXPECT_TRUE(p1.allFinite() && g1.allFinite() && D1.allFinite());
  EXPECT_EQ(p1, p2);
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(D1, D2);
  check_derivatives([](const auto& bb) { return std::make_unique<core::ModifiedUniversalJoint>(0, bb[0], 1, bb[1], kP, kP, kAxisI, kAxisJ); },
                    "modified_universal l=0");
}
TEST(Constraints, ZeroAtTheirInitialConfiguration) {
  const auto b = two_bodies();
  std::vector<std::unique_ptr<core::Constraint>> cs;
  cs.push_back(std::make_unique<core::GroundFixed>(1, b[1]));
  cs.push_back(std::make_unique<core::SphericalJoint>(0, b[0], 1, b[1], kP));
  cs.push_back(std::make_unique<core::RevoluteJoint>(0, b[0], 1, b[1], kP, kAxisJ));
  cs.push_back(std::make_unique<core::ConstantAngle>(0, b[0], 1, b[1], kAxisI));
  cs.push_back(std::make_unique<core::UniversalJoint>(0, b[0], 1, b[1], kP, kAxisI, kAxisJ));
  cs.push_back(std::make_unique<core::ModifiedUniversalJoint>(0, b[0], 1, b[1], kP, kP + Vec3(0.01, 0, -0.04), kAxisI, kAxisJ));
  Eigen::VectorXd q(14), v = Eigen::VectorXd::Zero(12);
  for (int k = 0; k < 2; ++k) { q.segment<3>(7 * k) = b[k].r0; q.segment<4>(7 * k + 3) = b[k].p0; }
  core::State s;
  core::make_state(2, q.data(), v.data(), 0.0, s);
  for (const auto& c : cs) {
    Eigen::VectorXd phi(c->rows());
    c->phi(s, phi);
    EXPECT_LE(phi.norm(), 1e-15) << c->type();
  }
}

TEST(EulerParameters, RateMatchesExponentialMap) {
  // ṗ = ½[-eᵀ; e0 I - ẽ] ω (global ω) against the derivative of A(t) = exp(ω̃ t) A0
  std::mt19937 rng(3);
  Eigen::VectorXd q, v;
  for (int trial = 0; trial < 10; ++trial) {
    random_coordinates(1, rng, q, v);
    const Vec4 p0 = q.segment<4>(3);
    const Vec3 w = v.segment<3>(3);
    const double h = 1e-6;
    const core::State sp = moved_state(1, q, v, h), sm = moved_state(1, q, v, -h);
    Vec4 pp = sp[0].p, pm = sm[0].p;
    if (pp.dot(p0) < 0) pp = -pp;
    if (pm.dot(p0) < 0) pm = -pm;
    const Vec4 fd = (pp - pm) / (2 * h);
    EXPECT_LE((core::euler_rate(p0, w) - fd).norm(), 1e-8);
    EXPECT_LE((core::rotation_from_euler(core::euler_from_rotation(core::rotation_from_euler(p0))) -
               core::rotation_from_euler(p0)).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace talus::test
