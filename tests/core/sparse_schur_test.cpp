// The sparse Schur complement (core/sparse_schur.h, docs/equations.md "Sparse Schur complement")
// against the dense one: at random states of a chain of rods on spherical joints (independent
// equations: the sparse LDLᵀ) and of a closed loop with redundant equations (the parallelogram
// four-bar: the sparse factorization refuses it and the dense rank-revealing solve takes over),
// both give the same accelerations and multipliers, and those satisfy the acceleration equations
// D v̇ = rhs and M v̇ + Dᵀ λ = g.
#include <random>

#include <gtest/gtest.h>

#include "runner/model.h"
#include "test_support.h"

namespace talus::test {
namespace {

using runner::json;

runner::Model load(const json& model) {
  const io::JsonDoc doc = io::JsonDoc::parse(model.dump(), "sparse_schur_test.json");
  runner::Errors errors;
  auto m = runner::build_model(doc, doc.root(), errors);
  errors.throw_if_any();
  return std::move(*m);
}

json chain(int n) {
  json bodies = json::array({{{"name", "base"}, {"mass_kg", 1.0}, {"inertia_kg_m2", {2e-4, 2e-4, 2e-4}},
                              {"position_m", {0, 0, 0}}, {"euler_parameters", {1, 0, 0, 0}}}});
  json joints = json::array({{{"name", "fix"}, {"type", "ground_fixed"}, {"body", "base"}}});
  for (int k = 1; k <= n; ++k) {
    bodies.push_back({{"name", "rod" + std::to_string(k)}, {"mass_kg", 0.5 + 0.1 * k}, {"inertia_kg_m2", {2e-4, 1.7e-3, 1.8e-3}},
                      {"position_m", {(k - 0.5) * 0.2, 0.0, 0.0}}, {"euler_parameters", {1, 0, 0, 0}}});
    joints.push_back({{"name", "j" + std::to_string(k)}, {"type", "spherical"}, {"body_i", "rod" + std::to_string(k)},
                      {"body_j", k == 1 ? "base" : "rod" + std::to_string(k - 1)}, {"point_m", {(k - 1) * 0.2, 0.0, 0.0}}});
  }
  return {{"name", "chain"}, {"gravity_m_s2", {0, 0, -9.81}}, {"bodies", bodies}, {"joints", joints},
          {"forces", json::array({{{"type", "gravity"}}})}};
}

// a parallelogram four-bar of revolute joints about z (26 equations of rank 23)
json four_bar() {
  auto rod = [](const std::string& name, double x0, double y0, double x1, double y1) {
    const double a = std::atan2(y1 - y0, x1 - x0);
    return json{{"name", name}, {"mass_kg", 1.0}, {"inertia_kg_m2", {1e-4, 0.02, 0.02}},
                {"position_m", {0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0}},
                {"euler_parameters", {std::cos(a / 2), 0.0, 0.0, std::sin(a / 2)}}};
  };
  auto rev = [](const std::string& name, const std::string& bi, const std::string& bj, double x, double y) {
    return json{{"name", name}, {"type", "revolute"}, {"body_i", bi}, {"body_j", bj}, {"point_m", {x, y, 0.0}}, {"axis", {0, 0, 1}}};
  };
  return {{"name", "four-bar"}, {"gravity_m_s2", {0, -9.81, 0}},
          {"bodies", json::array({rod("ground", 0, 0, 1, 0), rod("crank", 0, 0, 0, 0.5), rod("coupler", 0, 0.5, 1, 0.5),
                                  rod("rocker", 1, 0, 1, 0.5)})},
          {"joints", json::array({{{"name", "fix"}, {"type", "ground_fixed"}, {"body", "ground"}}, rev("a", "crank", "ground", 0, 0),
                                  rev("b", "coupler", "crank", 0, 0.5), rev("c", "rocker", "coupler", 1, 0.5),
                                  rev("d", "rocker", "ground", 1, 0)})},
          {"forces", json::array({{{"type", "gravity"}}})}};
}

// the accelerations and multipliers of both solvers at a state, and the residuals of the sparse ones
struct Compared {
  double dvdot = 0.0, dlambda = 0.0, scale_v = 0.0, scale_l = 0.0, residual = 0.0;
  int rank_dense = 0, rank_sparse = 0;
};

Compared compare(core::System& sys, const core::State& s) {
  Compared c;
  Eigen::VectorXd vd, ld, vs, ls;
  sys.set_schur_solver(core::SchurSolver::kDense);
  EXPECT_EQ(sys.accelerations(s, vd, ld), core::SolveStatus::kOk);
  c.rank_dense = sys.last_rank();
  sys.set_schur_solver(core::SchurSolver::kSparse);
  EXPECT_EQ(sys.accelerations(s, vs, ls), core::SolveStatus::kOk);
  c.rank_sparse = sys.last_rank();
  c.dvdot = (vd - vs).cwiseAbs().maxCoeff();
  c.dlambda = (ld - ls).cwiseAbs().maxCoeff();
  c.scale_v = vd.cwiseAbs().maxCoeff();
  c.scale_l = ld.cwiseAbs().maxCoeff();
  // M v̇ + Dᵀ λ = g (the Newton-Euler equations with the constraint forces)
  Eigen::VectorXd phi, gamma, g;
  Eigen::MatrixXd D;
  sys.assemble(s, phi, D, gamma);
  sys.applied_forces(s, g);
  Eigen::VectorXd Mv(sys.nv());
  for (int k = 0; k < sys.nb(); ++k) {
    const core::Body& b = sys.bodies()[static_cast<size_t>(k)];
    Mv.segment<3>(6 * k) = b.mass * vs.segment<3>(6 * k);
    Mv.segment<3>(6 * k + 3) = s[k].A * b.inertia.asDiagonal() * s[k].A.transpose() * vs.segment<3>(6 * k + 3);
  }
  c.residual = (Mv + D.transpose() * ls - g).cwiseAbs().maxCoeff() / std::max(1.0, g.cwiseAbs().maxCoeff());
  return c;
}

TEST(SparseSchur, ChainAgreesWithTheDenseSolve) {
  runner::Model m = load(chain(25));
  core::System& sys = *m.system;
  ASSERT_GE(sys.nc(), core::kSparseMinRows);
  EXPECT_TRUE(sys.sparse_schur());  // the automatic choice for a system of this size
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q, v;
    random_coordinates(sys.nb(), rng, q, v);
    core::State s;
    core::make_state(sys.nb(), q.data(), v.data(), 0.0, s);
    const Compared c = compare(sys, s);
    EXPECT_EQ(c.rank_sparse, sys.nc());
    EXPECT_LE(c.dvdot, 1e-9 * c.scale_v) << trial;
    EXPECT_LE(c.dlambda, 1e-9 * c.scale_l) << trial;
    EXPECT_LE(c.residual, 1e-10) << trial;
  }
}

// the dense path of a small system (body by body over the equations that join each body, its own
// Cholesky) against the whole equations of motion solved at once, [M Dᵀ; D 0] (v̇, λ) =
// (g, γ - 2α D v - β² Φ), by a full-pivoting LU: at random states of a short chain
TEST(SparseSchur, SmallDenseSolveMatchesTheFullEquations) {
  runner::Model m = load(chain(4));
  core::System& sys = *m.system;
  ASSERT_LT(sys.nc(), core::kSparseMinRows);
  EXPECT_FALSE(sys.sparse_schur());
  const double alpha = 3.0, beta = 7.0;
  sys.set_baumgarte(alpha, beta);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q, v;
    random_coordinates(sys.nb(), rng, q, v);
    core::State s;
    core::make_state(sys.nb(), q.data(), v.data(), 0.0, s);
    Eigen::VectorXd vdot, lambda;
    ASSERT_EQ(sys.accelerations(s, vdot, lambda), core::SolveStatus::kOk);
    EXPECT_EQ(sys.last_rank(), sys.nc());
    Eigen::VectorXd phi, gamma, g;
    Eigen::MatrixXd D;
    sys.assemble(s, phi, D, gamma);
    sys.applied_forces(s, g);
    const int nv = sys.nv(), nc = sys.nc();
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nv + nc, nv + nc);
    for (int k = 0; k < sys.nb(); ++k) {
      const core::Body& b = sys.bodies()[static_cast<size_t>(k)];
      K.block<3, 3>(6 * k, 6 * k) = b.mass * Mat3::Identity();
      K.block<3, 3>(6 * k + 3, 6 * k + 3) = s[k].A * b.inertia.asDiagonal() * s[k].A.transpose();
    }
    K.topRightCorner(nv, nc) = D.transpose();
    K.bottomLeftCorner(nc, nv) = D;
    Eigen::VectorXd rhs(nv + nc);
    rhs.head(nv) = g;
    rhs.tail(nc) = gamma - 2.0 * alpha * (D * v) - beta * beta * phi;
    const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
    EXPECT_LE((vdot - x.head(nv)).cwiseAbs().maxCoeff(), 1e-9 * x.head(nv).cwiseAbs().maxCoeff()) << trial;
    EXPECT_LE((lambda - x.tail(nc)).cwiseAbs().maxCoeff(), 1e-9 * x.tail(nc).cwiseAbs().maxCoeff()) << trial;
  }
}

TEST(SparseSchur, RedundantLoopFallsBackToTheRankRevealingSolve) {
  runner::Model m = load(four_bar());
  core::System& sys = *m.system;
  Eigen::VectorXd q, v;
  sys.initial_coordinates(q, v);
  // a velocity the loop allows: the crank and the rocker turning at 1 rad/s, the coupler translating
  for (int k : {1, 3}) v.segment<3>(6 * k + 3) = Eigen::Vector3d(0, 0, 1);
  v.segment<3>(6 * 1) = Eigen::Vector3d(-0.25, 0, 0);
  v.segment<3>(6 * 3) = Eigen::Vector3d(-0.25, 0, 0);
  v.segment<3>(6 * 2) = Eigen::Vector3d(-0.5, 0, 0);
  core::State s;
  core::make_state(sys.nb(), q.data(), v.data(), 0.0, s);
  const Compared c = compare(sys, s);
  EXPECT_EQ(c.rank_dense, 23);
  EXPECT_EQ(c.rank_sparse, 23);  // the sparse LDLᵀ refused, the pivoted Cholesky found the rank
  EXPECT_LE(c.dvdot, 1e-9 * c.scale_v);
  EXPECT_LE(c.dlambda, 1e-9 * c.scale_l);  // the same minimum-norm multipliers
  EXPECT_LE(c.residual, 1e-10);
}

}  // namespace
}  // namespace talus::test
