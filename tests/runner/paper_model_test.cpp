// The paper's model as built from experiments/paper.json: assembled initial configuration,
// degrees of freedom, the axes of docs/equations.md, and the free-motion invariants over 5 s at 1e-10:
// mechanical energy, constraint violation and Euler-parameter norm.
#include <cmath>

#include <gtest/gtest.h>

#include "runner/experiment.h"
#include "runner/model.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

const char* kPaper = TALUS_TEST_SOURCE_DIR "/experiments/paper.json";

const Experiment& paper() {
  static const Experiment ex = load_experiment(kPaper);
  return ex;
}
const CaseSpec& find_case(const std::string& study, const std::string& id) {
  for (const auto* c : paper().all_cases())
    if (c->study == study && c->id == id) return *c;
  throw std::runtime_error("no case " + study + "/" + id);
}

TEST(PaperModel, AssembledInitialConfigurationAndTwoDegreesOfFreedom) {
  for (const auto* c : paper().all_cases()) {
    Errors errors;
    auto m = build_model(paper().model_doc, c->model, errors);
    ASSERT_TRUE(m) << c->dir();
    Eigen::VectorXd q, v, phi, gamma;
    Eigen::MatrixXd D;
    m->system->initial_coordinates(q, v);
    core::State s;
    core::make_state(m->system->nb(), q.data(), v.data(), 0.0, s);
    m->system->assemble(s, phi, D, gamma);
    EXPECT_EQ(m->system->nq(), 21);  // 18 coordinates + the ground body's 3: 3 bodies x 7
    EXPECT_EQ(m->system->nc(), 16) << c->dir();
    EXPECT_LE(phi.norm(), 1e-15) << c->dir();
    // 18 velocities, 16 independent constraints: rank of D is 16, so 2 degrees of freedom
    Eigen::FullPivLU<Eigen::MatrixXd> lu(D);
    EXPECT_EQ(lu.rank(), 16) << c->dir();
    EXPECT_EQ(m->system->nv() - lu.rank(), 2) << c->dir();
  }
}

TEST(PaperModel, AxesFromProjectionAnglesMatchSpec) {
  Errors errors;
  const auto model = build_model(paper().model_doc, find_case("free-motion", "modified").model, errors);
  ASSERT_TRUE(model);
  const json& j = model->resolved["joints"][3];
  ASSERT_EQ(j["name"], "ankle");
  const double si[3] = {0.78304, 0.28191, 0.55442}, sj[3] = {0.10352, 0.98495, 0.13843};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["axis_i"][k].get<double>(), si[k], 5e-6);
    EXPECT_NEAR(j["axis_j"][k].get<double>(), sj[k], 5e-6);
  }
  // P_i = P + (0, 0, -l) with l = 0.0417 m
  EXPECT_NEAR(j["point_i_m"][2].get<double>(), 0.1080 - 0.0417, 1e-15);
}

class FreeMotion : public ::testing::TestWithParam<const char*> {};

TEST_P(FreeMotion, ConservesEnergyConstraintsAndEulerNorm) {
  const CaseSpec& c = find_case("free-motion", GetParam());
  ASSERT_EQ(c.solver.rtol, 1e-10);
  ASSERT_EQ(c.horizon_s, 5.0);
  const CaseResult r = run_case(c, paper().model_doc, true, c.horizon_s);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.rows, 5001);
  // mechanical energy (kinetic + gravitational) of a conservative system
  EXPECT_LE(r.energy_drift, 1e-7);
  EXPECT_LE(r.max_constraint_norm, 1e-8);
  // the norm of the Euler parameters at the horizon, and its excursions at the reporting instants
  EXPECT_LE(r.euler_norm_drift, 1e-10);
  EXPECT_LE(r.euler_norm_max_dev, 1e-9);
  std::printf("[free-motion/%s] energy drift %.2e, max |Phi| %.2e, Euler norm drift %.2e (max %.2e)\n", GetParam(),
              r.energy_drift, r.max_constraint_norm, r.euler_norm_drift, r.euler_norm_max_dev);
}

INSTANTIATE_TEST_SUITE_P(Joints, FreeMotion, ::testing::Values("classical", "modified"));

TEST(PaperModel, ClassicalCaseAndZeroLinkCaseAreTheSameMotion) {
  // free-motion/classical uses the universal joint, link-length/l0.0000 the modified joint with
  // l = 0, which must fall back to the classical equations: identical results
  const CaseResult a = run_case(find_case("free-motion", "classical"), paper().model_doc, true, 1.0);
  const CaseResult b = run_case(find_case("link-length", "l0.0000"), paper().model_doc, true, 1.0);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.timeseries_csv, b.timeseries_csv);
}

}  // namespace
}  // namespace talus::runner
