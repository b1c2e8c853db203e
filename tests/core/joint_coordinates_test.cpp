// An independent formulation: the foot-and-leg model written again in joint coordinates
// (tests/core/joint_coordinate_model.h: Kane's equations, exact velocity-product terms, RK4) and
// compared with the Cartesian engine run through the runner from experiments/paper.json.
//   - the reference itself: axes from the tilt formulas of docs/equations.md, velocities consistent with positions,
//     energy conserved, converged in its step;
//   - the Cartesian engine's main-foot centre of mass agrees with it within 1e-6 m over 5 s for
//     the classical and the modified joint (free motion);
//   - the same with the range-of-motion cone and the damper (docs/equations.md), within 1e-6 m;
//   - the modified joint tends to the classical one as l -> 0 (Cartesian engine).
#include "talus_source_dir.h"
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "joint_coordinate_model.h"
#include "runner/experiment.h"
#include "runner/simulate.h"

namespace talus::test {
namespace {

using jc::V3;
using jc::Y;

constexpr double kOut = 1e-3;  // the experiment's report step

const runner::Experiment& paper() {
  static const runner::Experiment e = runner::load_experiment(TALUS_SOURCE_DIR "/experiments/paper.json");
  return e;
}

runner::CaseSpec find_case(const std::string& study, const std::string& id) {
  for (const auto* c : paper().all_cases())
    if (c->study == study && c->id == id) return *c;
  ADD_FAILURE() << "no case " << study << "/" << id << " in experiments/paper.json";
  return {};
}

// main-foot centre of mass at t = 0, 0.001, ... from the runner's timeseries.csv (columns t,x,y,z,...)
std::vector<V3> engine_com(const runner::CaseSpec& spec, double horizon) {
  const runner::CaseResult r = runner::run_case(spec, paper().model_doc, true, horizon);
  EXPECT_TRUE(r.ok) << spec.dir() << ": " << r.error;
  std::vector<V3> out;
  std::istringstream in(r.timeseries_csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,x,y,z,", 0), 0u) << line;
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    char* end = nullptr;
    double v[4];
    for (double& x : v) {
      x = std::strtod(p, &end);
      p = end + 1;
    }
    EXPECT_NEAR(v[0], static_cast<double>(out.size()) * kOut, 1e-12);
    out.emplace_back(v[1], v[2], v[3]);
  }
  return out;
}

// cached: the free-motion runs serve two tests
const std::vector<V3>& engine_free_motion(const std::string& id) {
  static std::map<std::string, std::vector<V3>> cache;
  auto it = cache.find(id);
  if (it == cache.end()) it = cache.emplace(id, engine_com(find_case("free-motion", id), 5.0)).first;
  return it->second;
}

std::vector<V3> reference_com(double l, int substeps, long n_out = 5000) {
  const jc::FootModel m({l, false, false});
  const jc::Trajectory tr = jc::integrate_rk4(m, kOut, n_out, substeps);
  std::vector<V3> out;
  for (const Y& y : tr.y) out.push_back(m.com(y));
  return out;
}

double max_distance(const std::vector<V3>& a, const std::vector<V3>& b, size_t n) {
  double d = 0.0;
  for (size_t k = 0; k < n; ++k) d = std::max(d, (a[k] - b[k]).norm());
  return d;
}

TEST(JointCoordinateReference, AxesFollowSpecFormulas) {
  // docs/equations.md (Universal joints) gives them to 5 decimals
  const V3 si = jc::talocalcaneal_axis(), sj = jc::talocrural_axis();
  EXPECT_NEAR((si - V3(0.78304, 0.28191, 0.55442)).lpNorm<Eigen::Infinity>(), 0.0, 6e-6);
  EXPECT_NEAR((sj - V3(0.10352, 0.98495, 0.13843)).lpNorm<Eigen::Infinity>(), 0.0, 6e-6);
  EXPECT_NEAR(si.norm(), 1.0, 1e-15);
  EXPECT_NEAR(sj.norm(), 1.0, 1e-15);
}

TEST(JointCoordinateReference, VelocitiesAreDerivativesOfPositions) {
  // central difference of c(θ(t)) along θ(t) = θ0 + θ̇ t versus the partial-velocity formula
  for (double l : {0.0, 0.0417}) {
    const jc::FootModel m({l, false, false});
    const Y y(0.3, -0.7, 1.9, -2.4);
    const double h = 1e-6;
    for (int part : {0, 1}) {
      const Y yp(y(0) + h * y(2), y(1) + h * y(3), y(2), y(3));
      const Y ym(y(0) - h * y(2), y(1) - h * y(3), y(2), y(3));
      const V3 fd = (m.com(yp, part) - m.com(ym, part)) / (2 * h);
      EXPECT_LT((fd - m.com_velocity(y, part)).norm(), 1e-8 * m.com_velocity(y, part).norm()) << "l=" << l;
    }
  }
}

class ReferenceCase : public ::testing::TestWithParam<double> {};

TEST_P(ReferenceCase, ConservesEnergyAndIsConvergedInItsStep) {
  const double l = GetParam();
  const jc::FootModel m({l, false, false});
  const jc::Trajectory tr = jc::integrate_rk4(m, kOut, 5000, 10);  // h = 1e-4 s
  const double e0 = m.energy(tr.y.front());
  double drift = 0.0, ke_max = 0.0;
  for (const Y& y : tr.y) {
    drift = std::max(drift, std::abs(m.energy(y) - e0));
    ke_max = std::max(ke_max, m.energy(y) - m.energy(Y(y(0), y(1), 0.0, 0.0)));
  }
  std::printf("[reference l=%.4f] max |E - E0| = %.3e J over 5 s (max kinetic energy %.3f J)\n", l, drift, ke_max);
  EXPECT_GT(ke_max, 0.05);  // the foot really swings
  EXPECT_LT(drift, 1e-10 * ke_max);

  // halving the step changes the centre of mass by far less than the 1e-6 m tolerance below
  const std::vector<V3> a = reference_com(l, 10), b = reference_com(l, 20);
  const double dh = max_distance(a, b, a.size());
  std::printf("[reference l=%.4f] h = 1e-4 s vs 5e-5 s: max COM difference %.3e m\n", l, dh);
  EXPECT_LT(dh, 1e-9);
  double amp = 0.0;
  for (const V3& c : a) amp = std::max(amp, (c - a.front()).norm());
  EXPECT_GT(amp, 0.05);  // centimetres of motion: the comparison is not trivially satisfied
}

TEST(JointCoordinateReference, AdaptiveIntegratorAgreesWithFixedStep) {
  // the bench integrates the cone cases with the adaptive step-doubling RK4; on a smooth case it
  // must land on the fixed-step solution at every report instant
  const jc::FootModel m({0.0417, false, false});
  const jc::Trajectory a = jc::integrate_adaptive(m, kOut, 1000, 1e-12);
  const jc::Trajectory f = jc::integrate_rk4(m, kOut, 1000, 10);
  ASSERT_EQ(a.y.size(), f.y.size());
  double d = 0.0;
  for (size_t k = 0; k < a.y.size(); ++k) d = std::max(d, (m.com(a.y[k]) - m.com(f.y[k])).norm());
  EXPECT_LT(d, 1e-10);
  EXPECT_GT(a.steps, 0);
}

INSTANTIATE_TEST_SUITE_P(Joints, ReferenceCase, ::testing::Values(0.0, 0.0417),
                         [](const auto& info) { return info.param == 0.0 ? "classical" : "modified"; });

TEST(CartesianVsJointCoordinates, FreeMotionClassical) {
  const std::vector<V3>& eng = engine_free_motion("classical");
  const std::vector<V3> ref = reference_com(0.0, 10);
  ASSERT_EQ(eng.size(), ref.size());
  const double d = max_distance(eng, ref, ref.size());
  std::printf("[free-motion/classical] max |COM_cartesian - COM_joint| over 5 s = %.3e m\n", d);
  EXPECT_LT(d, 1e-6);
}

TEST(CartesianVsJointCoordinates, FreeMotionModified) {
  const std::vector<V3>& eng = engine_free_motion("modified");
  const std::vector<V3> ref = reference_com(0.0417, 10);
  ASSERT_EQ(eng.size(), ref.size());
  const double d = max_distance(eng, ref, ref.size());
  std::printf("[free-motion/modified] max |COM_cartesian - COM_joint| over 5 s = %.3e m\n", d);
  EXPECT_LT(d, 1e-6);
  // and the two joints really differ (by millimetres), so the agreement above is joint-specific
  EXPECT_GT(max_distance(eng, engine_free_motion("classical"), eng.size()), 1e-3);
}

// The accuracy target (1e-4 m) with the range-of-motion cone (and damper) in both formulations.
// The cone moment is only C¹ in the latitude (and C⁰ across the σ_max knots), so the reference is
// integrated by the adaptive step-doubling RK4, tolerance 1e-12 (its own error ~1e-11 m, bench).
class RangeOfMotionCase : public ::testing::TestWithParam<const char*> {};

TEST_P(RangeOfMotionCase, CartesianMatchesJointCoordinates) {
  const runner::CaseSpec spec = find_case("range-of-motion", GetParam());
  const std::string id = GetParam();
  const bool modified = id.rfind("modified", 0) == 0, damped = id.find("damped") != std::string::npos;
  const jc::FootModel m({modified ? 0.0417 : 0.0, true, damped});
  const jc::Trajectory tr = jc::integrate_adaptive(m, kOut, 5000, 1e-12);
  std::vector<V3> ref;
  double kappa_max = -1.0;
  for (const Y& y : tr.y) {
    ref.push_back(m.com(y));
    kappa_max = std::max(kappa_max, m.cone_angles(y).kappa);
  }
  EXPECT_GT(kappa_max, 0.1 * jc::kDeg);  // the foot really presses into the cone (0.3° damped, 2.2° undamped)
  const std::vector<V3> eng = engine_com(spec, 5.0);
  ASSERT_EQ(eng.size(), ref.size());
  const double d = max_distance(eng, ref, ref.size());
  std::printf("[range-of-motion/%s] max |COM_cartesian - COM_joint| over 5 s = %.3e m (max κ %.2f°)\n", GetParam(), d,
              kappa_max / jc::kDeg);
  EXPECT_LT(d, 1e-6);  // the target is 1e-4 m; measured 3.4e-8 m at most
}

INSTANTIATE_TEST_SUITE_P(Cases, RangeOfMotionCase,
                         ::testing::Values("classical", "modified", "classical-damped", "modified-damped"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

// max COM distance over 1 s between the modified joint with link length l and the classical joint
std::vector<double> limit_distances(std::initializer_list<double> lengths) {
  const std::vector<V3>& classical = engine_free_motion("classical");
  std::vector<double> dist;
  for (double l : lengths) {
    runner::CaseSpec spec = find_case("free-motion", "modified");
    bool set = false;
    for (auto& j : spec.model["joints"])
      if (j["name"] == "ankle") { j["link_length_m"] = l; set = true; }
    EXPECT_TRUE(set);
    const std::vector<V3> eng = engine_com(spec, 1.0);
    EXPECT_EQ(eng.size(), 1001u) << "l = " << l;
    dist.push_back(eng.size() == 1001u ? max_distance(eng, classical, eng.size()) : INFINITY);
    std::printf("[l -> 0] l = %.1e m: max |COM_modified - COM_classical| over 1 s = %.3e m\n", l, dist.back());
  }
  return dist;
}

TEST(CartesianModifiedJoint, ApproachesClassicalAsLinkVanishes) {
  const std::vector<double> d = limit_distances({1e-4, 5e-5});
  EXPECT_LT(d[0], 1e-4);
  // first order in l: halving l halves the distance (measured 0.500)
  EXPECT_NEAR(d[1] / d[0], 0.5, 0.05);
}

// l = 1e-5 m and below: with the link-length row as dᵀd - l² its gradient has size 2l and the
// Schur complement's reciprocal condition fell as l² (1.8e-14 at l = 1e-5, under the System's
// 1e-13 threshold: the run was refused at its first step); dd8abbc scales that row, and this
// test keeps it so.
TEST(CartesianModifiedJoint, TenMicronLinkApproachesClassical) {
  const std::vector<double> d = limit_distances({1e-5, 5e-6});
  EXPECT_LT(d[0], 1e-4);
  EXPECT_NEAR(d[1] / d[0], 0.5, 0.05);
}

}  // namespace
}  // namespace talus::test
