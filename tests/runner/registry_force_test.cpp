// A force type added only through the registry (a linear spring between two body points, defined
// here and nowhere else) appears in the time-series columns and closes the energy balance to the
// solver's tolerance: the loader, the columns and the balance follow from the registry alone.
#include <gtest/gtest.h>

#include "core/force_element.h"
#include "io/io.h"
#include "runner/elements.h"
#include "runner/model.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

using core::Vec3;

class LinearSpring final : public core::ForceElement {
 public:
  LinearSpring(int i, const core::Body& bi, int j, const core::Body& bj, const Vec3& Pi, const Vec3& Pj, double k, double l0)
      : i_(i), j_(j), si_(core::local_point(bi, Pi)), sj_(core::local_point(bj, Pj)), k_(k), l0_(l0) {}
  std::string_view type() const override { return "test_spring"; }
  std::vector<int> bodies() const override { return {i_, j_}; }
  void add_forces(const core::State& s, Eigen::Ref<Eigen::VectorXd> g) const override {
    const Vec3 pi = s[i_].A * si_, pj = s[j_].A * sj_;
    const Vec3 d = s[j_].r + pj - s[i_].r - pi;
    const double L = d.norm();
    const Vec3 f = k_ * (L - l0_) * d / L;  // on body i, towards body j when stretched
    g.segment<3>(6 * i_) += f;
    g.segment<3>(6 * i_ + 3) += pi.cross(f);
    g.segment<3>(6 * j_) -= f;
    g.segment<3>(6 * j_ + 3) -= pj.cross(f);
  }
  double potential_energy(const core::State& s) const override { return 0.5 * k_ * stretch(s) * stretch(s); }
  std::vector<std::string> output_names() const override { return {"stretch_m", "force_N", "stored_J"}; }
  void outputs(const core::State& s, double, double* out) const override {
    out[0] = stretch(s);
    out[1] = k_ * out[0];
    out[2] = potential_energy(s);
  }

 private:
  double stretch(const core::State& s) const {
    return (s[j_].point(sj_) - s[i_].point(si_)).norm() - l0_;
  }
  int i_, j_;
  Vec3 si_, sj_;
  double k_, l0_;
};

ForceType spring_type() {
  return {"test_spring", "linear spring between a point of body_i and a point of body_j",
          {{"body_i", KeyKind::kBody, true, "", ""}, {"body_j", KeyKind::kBody, true, "", ""},
           {"point_i_m", KeyKind::kPoint, true, "m", ""}, {"point_j_m", KeyKind::kPoint, true, "m", ""},
           {"stiffness_N_m", KeyKind::kNumber, true, "N/m", "", 0.0, 1e9},
           {"rest_length_m", KeyKind::kNumber, true, "m", "", 0.0, 1e3}},
          json::object(),
          [](ElementReader& r) -> std::unique_ptr<core::ForceElement> {
            auto bi = r.body("body_i");
            auto bj = r.body("body_j");
            auto Pi = r.point("point_i_m");
            auto Pj = r.point("point_j_m");
            auto k = r.number("stiffness_N_m");
            auto l0 = r.number("rest_length_m");
            if (!bi || !bj || !Pi || !Pj || !k || !l0) return nullptr;
            return std::make_unique<LinearSpring>(*bi, r.body_data(*bi), *bj, r.body_data(*bj), *Pi, *Pj, *k, *l0);
          }};
}

const char* kModel = R"({
  "name": "a box on a spring under a fixed one", "gravity_m_s2": [0, 0, -9.81], "observe": "box",
  "bodies": [
    {"name": "box", "mass_kg": 0.8, "inertia_kg_m2": [0.002, 0.003, 0.004], "position_m": [0.05, 0.0, -0.3],
     "euler_parameters": [1, 0, 0, 0], "velocity_m_s": [0.3, -0.2, 0.1], "angular_velocity_rad_s": [1.0, 2.0, -0.5]},
    {"name": "base", "mass_kg": 1.0, "inertia_kg_m2": [0.01, 0.01, 0.01], "position_m": [0, 0, 0],
     "euler_parameters": [1, 0, 0, 0]}],
  "joints": [{"name": "base_fixed", "type": "ground_fixed", "body": "base"}],
  "forces": [
    {"name": "gravity", "type": "gravity"},
    {"name": "spring", "type": "test_spring", "body_i": "box", "body_j": "base",
     "point_i_m": [0.07, 0.01, -0.28], "point_j_m": [0.0, 0.0, -0.02], "stiffness_N_m": 60.0, "rest_length_m": 0.15}]
})";

CaseSpec spring_case(double horizon) {
  CaseSpec c;
  c.study = "registry";
  c.id = "spring";
  c.horizon_s = horizon;
  c.report_step_s = 0.01;
  c.model = json::parse(kModel);
  return c;
}

TEST(RegistryForce, UnregisteredTypeIsRefusedThenRegisteredTypeRunsAndBalancesEnergy) {
  const io::JsonDoc doc = io::JsonDoc::parse(kModel, "spring.json");
  if (!find_force_type("test_spring")) {
    Errors errors;
    EXPECT_FALSE(build_model(doc, doc.root(), errors));
    EXPECT_FALSE(errors.empty());
  }
  register_force_type(spring_type());
  const CaseResult r = run_case(spring_case(2.0), doc, true, 2.0);
  ASSERT_TRUE(r.ok) << r.error;
  const io::Table t = io::parse_csv(r.timeseries_csv, "spring/timeseries.csv");
  for (const char* c : {"spring.stretch_m", "spring.force_N", "spring.stored_J", "gravity.potential_J"})
    EXPECT_GE(t.column(c), 0) << c;
  const auto kin = t.series("kinetic"), pot = t.series("potential"), sys_stored = t.series("stored"), bal = t.series("energy_balance"),
             stored = t.series("spring.stored_J"), grav = t.series("gravity.potential_J"), stretch = t.series("spring.stretch_m");
  double worst = 0.0, swing = 0.0, smin = 1e9, smax = -1e9;
  for (size_t i = 0; i < bal.size(); ++i) {
    EXPECT_NEAR(pot[i], grav[i], 1e-12);             // potential: the fields (gravity)
    EXPECT_NEAR(sys_stored[i], stored[i], 1e-12);    // stored: the elastic elements (the spring)
    worst = std::max(worst, std::abs(bal[i]));
    swing = std::max(swing, std::abs(kin[i] - kin[0]));
    smin = std::min(smin, stretch[i]);
    smax = std::max(smax, stretch[i]);
  }
  std::printf("spring: stretch %.4f..%.4f m, kinetic swing %.3f J, max |energy balance| %.2e J\n", smin, smax, swing, worst);
  EXPECT_GT(smax - smin, 0.05) << "the spring hardly moved";
  EXPECT_GT(swing, 0.1);
  // the solver's tolerance is 1e-10 (relative and absolute): the balance closes to a few 1e-9 of the energies
  EXPECT_LT(worst, 1e-7 * swing);
}

}  // namespace
}  // namespace talus::runner
