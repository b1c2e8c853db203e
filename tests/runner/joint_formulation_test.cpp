// The joint-coordinate formulation ("coordinates": "joint", core/joint_space.h) against the
// Cartesian one on whole runs: the paper's cases (a tree with a lock left as an equation, the cone,
// the damper), and the IFToMM four-bar benchmark A02 (three loops closed by revolute equations,
// redundant in the plane, through the singular positions). The two forms integrate the same
// equations of motion in other unknowns, so their trajectories agree to the solver's tolerance;
// the joints of the tree hold exactly and the loop equations to the Baumgarte rates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/cvode_integrator.h"
#include "io/io.h"
#include "runner/experiment.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

struct Pair {
  CaseResult cart, joint;
  double distance = 0.0;  // max distance of the observed centre of mass
};

Pair run_both(const Experiment& ex, const CaseSpec& c) {
  CaseSpec a = c, b = c;
  a.solver.coordinates = core::Coordinates::kCartesian;
  b.solver.coordinates = core::Coordinates::kJoint;
  Pair p{run_case(a, ex.model_doc, true, c.horizon_s), run_case(b, ex.model_doc, true, c.horizon_s), 0.0};
  EXPECT_TRUE(p.cart.ok) << p.cart.error;
  EXPECT_TRUE(p.joint.ok) << p.joint.error;
  if (!p.cart.ok || !p.joint.ok) return p;
  const io::Table ta = io::parse_csv(p.cart.timeseries_csv, "cartesian/timeseries.csv");
  const io::Table tb = io::parse_csv(p.joint.timeseries_csv, "joint/timeseries.csv");
  EXPECT_EQ(ta.columns, tb.columns);
  const auto xa = ta.series("x"), ya = ta.series("y"), za = ta.series("z");
  const auto xb = tb.series("x"), yb = tb.series("y"), zb = tb.series("z");
  EXPECT_EQ(xa.size(), xb.size());
  for (size_t i = 0; i < std::min(xa.size(), xb.size()); ++i)
    p.distance = std::max(p.distance, std::hypot(xa[i] - xb[i], ya[i] - yb[i], za[i] - zb[i]));
  return p;
}

const Experiment& paper() {
  static const Experiment ex = load_experiment(TALUS_TEST_SOURCE_DIR "/experiments/paper.json");
  return ex;
}

const CaseSpec& paper_case(const std::string& study, const std::string& id) {
  for (const auto* c : paper().all_cases())
    if (c->study == study && c->id == id) return *c;
  throw std::runtime_error("no case " + study + "/" + id);
}

struct Named {
  const char* study;
  const char* id;
};
class JointFormulationPaper : public ::testing::TestWithParam<Named> {};

TEST_P(JointFormulationPaper, FollowsTheCartesianRun) {
  const CaseSpec& c = paper_case(GetParam().study, GetParam().id);
  const Pair p = run_both(paper(), c);
  std::printf("[%s/%s] joint vs Cartesian coordinates (%s, rtol %g): max distance %.2e m; max |Phi| %.2e (Cartesian %.2e); "
              "energy drift %.2e (%.2e); RHS %ld (%ld), steps %ld (%ld)\n",
              GetParam().study, GetParam().id, core::method_name(c.solver.method), c.solver.rtol, p.distance,
              p.joint.max_constraint_norm, p.cart.max_constraint_norm, p.joint.energy_drift, p.cart.energy_drift,
              p.joint.counters.nfe, p.cart.counters.nfe, p.joint.counters.nsteps, p.cart.counters.nsteps);
  // the foot's centre of mass moves about 0.1 m; both runs hold it to their tolerance (1e-10)
  EXPECT_LT(p.distance, 1e-7);
  // the tree's joints hold by construction (to rounding), the lock to its Baumgarte rates
  EXPECT_LT(p.joint.max_constraint_norm, 1e-9);
  EXPECT_LT(p.joint.energy_drift, std::max(1e-8, 10.0 * p.cart.energy_drift));
}

INSTANTIATE_TEST_SUITE_P(Cases, JointFormulationPaper,
                         ::testing::Values(Named{"free-motion", "modified"}, Named{"range-of-motion", "classical-damped"},
                                           Named{"range-of-motion", "modified"}, Named{"link-length", "l0.0000"}),
                         [](const auto& info) {
                           std::string s = std::string(info.param.study) + "_" + info.param.id;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

class JointFormulationExamples : public ::testing::TestWithParam<const char*> {};

// the shipped examples: spherical joints (balls: Euler-parameter coordinates), a revolute crane
TEST_P(JointFormulationExamples, FollowsTheCartesianRun) {
  const Experiment ex = load_experiment(std::string(TALUS_TEST_SOURCE_DIR) + "/experiments/examples/" + GetParam() + ".json");
  const CaseSpec& c = *ex.all_cases()[0];
  const Pair p = run_both(ex, c);
  std::printf("[%s] joint vs Cartesian coordinates: max distance %.2e m; max |Phi| %.2e (Cartesian %.2e); energy drift %.2e "
              "(%.2e); RHS %ld (%ld)\n",
              GetParam(), p.distance, p.joint.max_constraint_norm, p.cart.max_constraint_norm, p.joint.energy_drift,
              p.cart.energy_drift, p.joint.counters.nfe, p.cart.counters.nfe);
  EXPECT_LT(p.distance, 1e-6);
  EXPECT_LT(p.joint.max_constraint_norm, 1e-12);  // no equation is left: the joints hold to rounding
  EXPECT_LT(p.joint.energy_drift, std::max(1e-8, 10.0 * p.cart.energy_drift));
}

INSTANTIATE_TEST_SUITE_P(Examples, JointFormulationExamples, ::testing::Values("double_pendulum", "chain5", "crane"));

TEST(JointFormulation, FourBarLoopsThroughTheSingularPositions) {
  const Experiment ex = load_experiment(TALUS_TEST_SOURCE_DIR "/experiments/benchmarks/a02.json");
  ASSERT_FALSE(ex.all_cases().empty());
  const Pair p = run_both(ex, *ex.all_cases()[0]);
  std::printf("A02 joint vs Cartesian coordinates: max distance %.2e m, max |Phi| %.2e (Cartesian %.2e), energy drift %.2e "
              "(%.2e)\n",
              p.distance, p.joint.max_constraint_norm, p.cart.max_constraint_norm, p.joint.energy_drift, p.cart.energy_drift);
  // both follow the exact solution within 1e-5 m (the benchmark's claim A02-trajectory)
  EXPECT_LT(p.distance, 2e-5);
  EXPECT_LE(p.joint.max_constraint_norm, 1e-8);  // the claim A02-singular's bound
}

TEST(JointFormulation, ExperimentNamesTheFormulationAndAModelOutsideItIsRefused) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& model, const std::string& solver) {
    const std::string path = dir + "/" + name;
    io::write_file(path, R"({"name": "k", "model": ")" + model + R"(", "defaults": {"horizon_s": 0.05, "solver": )" + solver +
                             R"(}, "studies": [{"id": "s", "title": "s", "cases": [{"id": "a", "label": "a"}]}]})");
    return path;
  };
  const std::string foot = std::string(TALUS_TEST_SOURCE_DIR) + "/experiments/models/foot_leg.json";
  const Experiment ex = load_experiment(write("joint.json", foot, R"({"coordinates": "joint"})"));
  ASSERT_EQ(ex.all_cases().size(), 1u);
  EXPECT_EQ(ex.all_cases()[0]->solver.coordinates, core::Coordinates::kJoint);
  try {
    load_experiment(write("wrong.json", foot, R"({"coordinates": "minimal"})"));
    ADD_FAILURE() << "an unknown formulation was accepted";
  } catch (const std::exception& err) {
    EXPECT_NE(std::string(err.what()).find("\"joint\""), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("wrong.json:"), std::string::npos) << err.what();
  }
  // a distance joint has no screws: refused as the experiment loads, at the key, naming the body
  // the tree cannot reach and its joints
  const std::string pendulum = std::string(TALUS_TEST_SOURCE_DIR) + "/experiments/benchmarks/models/a01_pendulum.json";
  try {
    load_experiment(write("distance.json", pendulum, R"({"coordinates": "joint"})"));
    ADD_FAILURE() << "a model joined by a distance joint was accepted for joint coordinates";
  } catch (const std::exception& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("distance.json:"), std::string::npos) << what;
    EXPECT_NE(what.find("/defaults/solver/coordinates"), std::string::npos) << what;
    EXPECT_NE(what.find("body 'bob'"), std::string::npos) << what;
    EXPECT_NE(what.find("distance"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace talus::runner
