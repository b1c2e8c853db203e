// The range-of-motion study over 5 s: without dissipation the energy kinetic + gravitational +
// the cone's stored energy is conserved; with dissipation kinetic + gravitational + stored +
// |damper work| is; with dissipation the foot comes to rest against the plantarflexion limit.
#include <cmath>

#include <gtest/gtest.h>

#include "io/io.h"
#include "runner/experiment.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

const Experiment& paper() {
  static const Experiment ex = load_experiment(TALUS_TEST_SOURCE_DIR "/experiments/paper.json");
  return ex;
}

struct Rom {
  CaseResult r;
  io::Table t;
};

Rom run(const std::string& id) {
  for (const auto* c : paper().all_cases())
    if (c->study == "range-of-motion" && c->id == id) {
      Rom out{run_case(*c, paper().model_doc, true, c->horizon_s), {}};
      out.t = io::parse_csv(out.r.timeseries_csv, id + "/timeseries.csv");
      return out;
    }
  throw std::runtime_error("no case " + id);
}

class RomEnergy : public ::testing::TestWithParam<const char*> {};

TEST_P(RomEnergy, BalanceHoldsToTheIntegrationTolerance) {
  const Rom c = run(GetParam());
  ASSERT_TRUE(c.r.ok) << c.r.error;
  const auto e = c.t.series("energy"), bal = c.t.series("energy_balance"), m = c.t.series("ankle_rom.moment_N_m"),
             w = c.t.series("ankle_damper.work_J"), stored = c.t.series("ankle_rom.stored_J"), kin = c.t.series("kinetic"),
             pot = c.t.series("potential"), sys_stored = c.t.series("stored"), grav = c.t.series("gravity.potential_J"), power = c.t.series("ankle_damper.power_W"),
             t = c.t.series("t");
  const bool damped = std::string(GetParam()).find("damped") != std::string::npos;
  int contacts = 0;
  double worst = 0.0;
  for (size_t i = 0; i < e.size(); ++i) {
    if (i && m[i] > 0 && m[i - 1] == 0) ++contacts;
    worst = std::max(worst, std::abs(bal[i]));
    // the balance column is what it says it is
    // potential is the fields' energy (gravity), stored the elastic elements' (the cone),
    // energy = kinetic + potential (the mechanical energy)
    EXPECT_NEAR(pot[i], grav[i], 1e-12);
    EXPECT_NEAR(sys_stored[i], stored[i], 1e-12);
    EXPECT_NEAR(e[i], kin[i] + pot[i], 1e-12);
    EXPECT_NEAR(bal[i], kin[i] + pot[i] + stored[i] - w[i] - (kin[0] + pot[0] + stored[0] - w[0]), 1e-12);
    if (damped) EXPECT_LE(w[i], 0.0);
    else EXPECT_EQ(w[i], 0.0);
    // the work column integrates the power column (trapezoidal rule, loose)
    if (i && damped) {
      EXPECT_NEAR(w[i] - w[i - 1], 0.5 * (power[i] + power[i - 1]) * (t[i] - t[i - 1]), 1e-4 * std::abs(e[0]) + 1e-6);
    }
  }
  EXPECT_GT(contacts, 0) << "the foot never reached the cone";
  EXPECT_LE(worst, 1e-7 * std::abs(e[0]));
  std::printf("[%s] %d contacts, max |energy balance| %.2e J (E0 = %.4f J), damper work %.4f J\n", GetParam(),
              contacts, worst, e[0], w.back());
  if (damped) {
    // the energy falls: the damper took it
    EXPECT_LT(e.back(), e[0] - 0.1);
  } else {
    // no dissipation: kinetic + gravitational energy only dips while the cone stores it
    EXPECT_NEAR(kin.back() + grav.back() + stored.back(), e[0], 1e-7 * std::abs(e[0]));
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, RomEnergy, ::testing::Values("classical", "modified", "classical-damped", "modified-damped"));

class RomRest : public ::testing::TestWithParam<const char*> {};

TEST_P(RomRest, DampedFootComesToRestAgainstThePlantarflexionLimit) {
  const Rom c = run(GetParam());
  ASSERT_TRUE(c.r.ok) << c.r.error;
  const auto t = c.t.series("t"), lat = c.t.series("ankle_rom.latitude_deg"), lon = c.t.series("ankle_rom.longitude_deg"),
             smax = c.t.series("ankle_rom.sigma_max_deg"), vx = c.t.series("vx"), vy = c.t.series("vy"), vz = c.t.series("vz");
  const size_t n = t.size() - 1;
  const double speed_end = std::sqrt(vx[n] * vx[n] + vy[n] * vy[n] + vz[n] * vz[n]);
  const size_t one_s_before = n - 1000;
  const double speed_before = std::sqrt(vx[one_s_before] * vx[one_s_before] + vy[one_s_before] * vy[one_s_before] +
                                        vz[one_s_before] * vz[one_s_before]);
  std::printf("[%s] at %.1f s: latitude %.4f deg (sigma_max %.1f), longitude %.2f deg, speed %.2e m/s (%.2e at %.1f s)\n",
              GetParam(), t[n], lat[n], smax[n], lon[n], speed_end, speed_before, t[one_s_before]);
  // in the plantarflexion sector, just past its 35° limit (inside the cubic transition band)
  EXPECT_TRUE(lon[n] < 45.0 || lon[n] > 315.0);
  EXPECT_NEAR(smax[n], 35.0, 1e-9);
  EXPECT_GT(lat[n], 35.0);
  EXPECT_LT(lat[n], 35.0 + 11.5);
  // velocity → 0
  EXPECT_LT(speed_end, 1e-4);
  EXPECT_LT(speed_end, speed_before);
}

INSTANTIATE_TEST_SUITE_P(Cases, RomRest, ::testing::Values("classical-damped", "modified-damped"));

}  // namespace
}  // namespace talus::runner
