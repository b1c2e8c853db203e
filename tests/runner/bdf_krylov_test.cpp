// bdf_krylov (CVODE BDF with matrix-free GMRES and difference-quotient Jacobian-times-vector
// products, core/cvode_integrator.h) against the dense BDF and a tight reference: a spatial chain
// of rods on spherical joints (non-stiff), and the paper's range-of-motion cases, where the cone's
// contact makes the problem stiff (docs/equations.md, "Integration methods").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/cvode_integrator.h"
#include "io/io.h"
#include "runner/experiment.h"
#include "runner/model.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

// n rods (0.5 kg, 0.2 m) on spherical joints from a fixed base, horizontal along x, the free end
// moving out of the plane, gravity -z
json rod_chain(int n) {
  json bodies = json::array({{{"name", "base"}, {"mass_kg", 1.0}, {"inertia_kg_m2", {2e-4, 2e-4, 2e-4}},
                              {"position_m", {0, 0, 0}}, {"euler_parameters", {1, 0, 0, 0}}}});
  json joints = json::array({{{"name", "fix"}, {"type", "ground_fixed"}, {"body", "base"}}});
  for (int k = 1; k <= n; ++k) {
    json b = {{"name", "rod" + std::to_string(k)}, {"mass_kg", 0.5}, {"length_m", 0.2},
              {"inertia_kg_m2", {2.25e-4, 1.78e-3, 1.78e-3}}, {"position_m", {(k - 0.5) * 0.2, 0.0, 0.0}},
              {"euler_parameters", {1, 0, 0, 0}}};
    if (k == n) b["velocity_m_s"] = {0.0, 0.5, 0.0}, b["angular_velocity_rad_s"] = {0.0, 0.0, 2.5};
    bodies.push_back(b);
    joints.push_back({{"name", "s" + std::to_string(k)}, {"type", "spherical"}, {"body_i", "rod" + std::to_string(k)},
                      {"body_j", k == 1 ? "base" : "rod" + std::to_string(k - 1)}, {"point_m", {(k - 1) * 0.2, 0.0, 0.0}}});
  }
  return {{"name", "chain"}, {"gravity_m_s2", {0, 0, -9.81}}, {"observe", "rod" + std::to_string(n)},
          {"bodies", bodies}, {"joints", joints}, {"forces", json::array({{{"type", "gravity"}}})}};
}

struct ChainRun {
  core::SolverCounters c;
  std::vector<core::Vec3> end;  // the free rod's centre of mass every 0.01 s
};

ChainRun run_chain(int n, core::Method method, double tol, double horizon) {
  const io::JsonDoc doc = io::JsonDoc::parse(rod_chain(n).dump(), "chain.json");
  Errors errors;
  auto m = build_model(doc, doc.root(), errors);
  errors.throw_if_any();
  core::SolverSettings st;
  st.method = method;
  st.rtol = st.atol = tol;
  if (method == core::Method::kAdams) st.max_order = 12;
  core::CvodeIntegrator integ(*m->system, st);
  ChainRun r;
  const int steps = static_cast<int>(std::lround(horizon / 0.01));
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) integ.advance_to(k * 0.01);
    const double* y = integ.y();
    r.end.emplace_back(y[7 * n], y[7 * n + 1], y[7 * n + 2]);
  }
  r.c = integ.counters();
  return r;
}

double max_distance(const std::vector<core::Vec3>& a, const std::vector<core::Vec3>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) d = std::max(d, (a[k] - b[k]).norm());
  return d;
}

TEST(BdfKrylov, ChainMatchesDenseBdfAndTheTightReference) {
  // 10 rods (144 states), 2 s; the reference is Adams at rtol = atol = 1e-13 (an independent method)
  const int n = 10;
  const double horizon = 2.0;
  const ChainRun ref = run_chain(n, core::Method::kAdams, 1e-13, horizon);
  const ChainRun dense = run_chain(n, core::Method::kBdf, 1e-10, horizon);
  const ChainRun krylov = run_chain(n, core::Method::kBdfKrylov, 1e-10, horizon);
  const double e_dense = max_distance(dense.end, ref.end), e_krylov = max_distance(krylov.end, ref.end);
  std::printf("chain of %d rods, %g s, rtol = atol = 1e-10: error bdf %.2e m (%ld steps, %ld + %ld RHS), bdf_krylov %.2e m "
              "(%ld steps, %ld + %ld RHS, %ld GMRES iterations, %ld linear convergence failures)\n",
              n, horizon, e_dense, dense.c.nsteps, dense.c.nfe, dense.c.nfe_ls, e_krylov, krylov.c.nsteps, krylov.c.nfe,
              krylov.c.nfe_ls, krylov.c.nli, krylov.c.nlcf);
  // the free end swings about 1.5 m: both methods hold it to the order the tolerance allows, and the
  // Krylov solve costs no accuracy against the dense one (the same BDF, only the linear solves differ)
  EXPECT_LT(e_krylov, 5e-8);
  EXPECT_LT(e_krylov, 10.0 * e_dense + 1e-9);
  // matrix-free: no Jacobian formed, the linear solver's RHS evaluations are its products
  EXPECT_EQ(krylov.c.nje, 0);
  EXPECT_GT(krylov.c.nli, 0);
  EXPECT_GT(krylov.c.nfe_ls, 0);
  EXPECT_GT(dense.c.nje, 0);
}

const Experiment& paper() {
  static const Experiment ex = load_experiment(TALUS_TEST_SOURCE_DIR "/experiments/paper.json");
  return ex;
}

const CaseSpec& rom_case(const std::string& id) {
  for (const auto* c : paper().all_cases())
    if (c->study == "range-of-motion" && c->id == id) return *c;
  throw std::runtime_error("no case range-of-motion/" + id);
}

class BdfKrylovCone : public ::testing::TestWithParam<const char*> {};

TEST_P(BdfKrylovCone, MatchesDenseBdfThroughTheContacts) {
  // the case as the experiment sets it (rtol = atol = 1e-10, 5 s) with each BDF variant
  CaseSpec dense = rom_case(GetParam()), krylov = dense;
  dense.solver.method = core::Method::kBdf;
  krylov.solver.method = core::Method::kBdfKrylov;
  const CaseResult rd = run_case(dense, paper().model_doc, true, dense.horizon_s);
  const CaseResult rk = run_case(krylov, paper().model_doc, true, krylov.horizon_s);
  ASSERT_TRUE(rd.ok) << rd.error;
  ASSERT_TRUE(rk.ok) << rk.error;
  const io::Table td = io::parse_csv(rd.timeseries_csv, "bdf/timeseries.csv");
  const io::Table tk = io::parse_csv(rk.timeseries_csv, "bdf_krylov/timeseries.csv");
  const auto xd = td.series("x"), yd = td.series("y"), zd = td.series("z");
  const auto xk = tk.series("x"), yk = tk.series("y"), zk = tk.series("z"), m = tk.series("ankle_rom.moment_N_m"),
             bal = tk.series("energy_balance"), e = tk.series("energy");
  ASSERT_EQ(xd.size(), xk.size());
  double d = 0.0, worst_balance = 0.0;
  int contacts = 0;
  for (size_t i = 0; i < xk.size(); ++i) {
    d = std::max(d, std::hypot(xk[i] - xd[i], yk[i] - yd[i], zk[i] - zd[i]));
    worst_balance = std::max(worst_balance, std::abs(bal[i]));
    if (i && m[i] > 0 && m[i - 1] == 0) ++contacts;
  }
  std::printf("[%s] bdf_krylov vs bdf: max distance of the foot's centre of mass %.2e m, %d contacts, max |energy balance| "
              "%.2e J; bdf %ld steps %ld + %ld RHS, bdf_krylov %ld steps %ld + %ld RHS, %ld GMRES iterations, %ld linear "
              "convergence failures\n",
              GetParam(), d, contacts, worst_balance, rd.counters.nsteps, rd.counters.nfe, rd.counters.nfe_ls, rk.counters.nsteps,
              rk.counters.nfe, rk.counters.nfe_ls, rk.counters.nli, rk.counters.nlcf);
  EXPECT_GT(contacts, 0) << "the foot never reached the cone";
  // the stiff contacts are integrated as accurately as with the dense solver
  EXPECT_LT(d, 1e-7);
  // and the energy balance closes as it does with the dense solver (tests/runner/rom_study_test.cpp)
  EXPECT_LE(worst_balance, 1e-7 * std::abs(e[0]));
  EXPECT_EQ(rk.counters.nje, 0);
  EXPECT_GT(rk.counters.nli, 0);
}

INSTANTIATE_TEST_SUITE_P(Cases, BdfKrylovCone, ::testing::Values("classical", "modified-damped"));

TEST(BdfKrylov, ExperimentNamesTheMethodAndItsSubspace) {
  // "method": "bdf_krylov" and "krylov_max_dim" reach the solver settings; a wrong name lists bdf_krylov
  const std::string dir = ::testing::TempDir();
  const std::string model = std::string(TALUS_TEST_SOURCE_DIR) + "/experiments/models/foot_leg.json";
  auto write = [&](const std::string& name, const std::string& solver) {
    const std::string path = dir + "/" + name;
    io::write_file(path, R"({"name": "k", "model": ")" + model + R"(", "defaults": {"horizon_s": 0.1, "solver": )" + solver +
                             R"(}, "studies": [{"id": "s", "title": "s", "cases": [{"id": "a", "label": "a"}]}]})");
    return path;
  };
  const Experiment ex = load_experiment(write("krylov.json", R"({"method": "bdf_krylov", "krylov_max_dim": 7})"));
  ASSERT_EQ(ex.all_cases().size(), 1u);
  EXPECT_EQ(ex.all_cases()[0]->solver.method, core::Method::kBdfKrylov);
  EXPECT_EQ(ex.all_cases()[0]->solver.krylov_max_dim, 7);
  try {
    load_experiment(write("wrong.json", R"({"method": "krylov"})"));
    ADD_FAILURE() << "an unknown method was accepted";
  } catch (const std::exception& err) {
    EXPECT_NE(std::string(err.what()).find("\"bdf_krylov\""), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace talus::runner
