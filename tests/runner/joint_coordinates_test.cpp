// Joint coordinates: the angles a run reports (time-series columns <joint>.angle_j_deg, ... and the
// OpenSim motion file coordinates.mot) equal the angles computed here from the saved poses by
// another route (q_j from where s_i has turned about s_j, q_i from the axis-angle of the rest of the
// foot's rotation) within 1e-9 rad; rebuilt as Rot(s_j, q_j) Rot(s_i0, q_i) they give the foot's
// saved rotation to within the constraints' own error; the reported rates are the time
// derivatives of the angles (central differences); the .mot's names are the exported models'.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <unistd.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "io/io.h"
#include "io/run_folder.h"
#include "runner/experiment.h"
#include "runner/simulate.h"

namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

struct Table {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  int col(const std::string& c) const {
    for (size_t k = 0; k < cols.size(); ++k)
      if (cols[k] == c) return static_cast<int>(k);
    ADD_FAILURE() << "no column " << c;
    return 0;
  }
};

Table csv(const std::string& text, char sep) {
  Table t;
  std::istringstream in(text);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream h(line);
  while (std::getline(h, cell, sep)) t.cols.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream l(line);
    while (std::getline(l, cell, sep)) r.push_back(std::stod(cell));
    t.rows.push_back(r);
  }
  return t;
}

TEST(JointCoordinates, TheMotFileReproducesThePosesAndItsRatesAreItsDerivatives) {
  const auto ex = talus::runner::load_experiment(fs::path(TALUS_TEST_SOURCE_DIR) / "experiments/paper.json");
  for (const char* id : {"free-motion/modified", "free-motion/classical"}) {
    const talus::runner::CaseSpec* c = nullptr;
    for (const auto* k : ex.all_cases())
      if (k->dir() == id) c = k;
    ASSERT_NE(c, nullptr);
    talus::runner::CaseSpec spec = *c;
    spec.horizon_s = 1.0;
    const auto r = talus::runner::run_case(spec, ex.model_doc, true, spec.horizon_s);
    ASSERT_TRUE(r.ok) << r.error;
    // the motion file: OpenSim's header, degrees, the coordinates of the exported models
    const std::string mot = r.coordinates_mot;
    ASSERT_NE(mot.find("inDegrees=yes\nendheader\n"), std::string::npos);
    const Table m = csv(mot.substr(mot.find("endheader\n") + 10), '\t');
    EXPECT_EQ(m.cols, (std::vector<std::string>{"time", "mtp", "ankle_j", "ankle_i"}));
    const Table ts = csv(r.timeseries_csv, ',');
    const Table poses = csv(r.poses_csv, ',');
    ASSERT_EQ(m.rows.size(), ts.rows.size());
    ASSERT_EQ(m.rows.size(), poses.rows.size());
    // s_j fixed in the (fixed) leg, s_i where the file puts it, from the first row of poses.csv
    const Vector3d sj(poses.rows[0][poses.col("ankle.sj.x")], poses.rows[0][poses.col("ankle.sj.y")], poses.rows[0][poses.col("ankle.sj.z")]);
    const Vector3d si0(poses.rows[0][poses.col("ankle.si.x")], poses.rows[0][poses.col("ankle.si.y")], poses.rows[0][poses.col("ankle.si.z")]);
    const int e0 = poses.col("main_foot.e0");
    double worst = 0.0, worst_angle = 0.0;
    const int csi = poses.col("ankle.si.x");
    for (size_t k = 0; k < m.rows.size(); ++k) {
      const double qj = m.rows[k][2] * kDeg, qi = m.rows[k][3] * kDeg;
      EXPECT_EQ(m.rows[k][2], ts.rows[k][ts.col("ankle.angle_j_deg")]);
      EXPECT_EQ(m.rows[k][3], ts.rows[k][ts.col("ankle.angle_i_deg")]);
      EXPECT_LT(std::abs(m.rows[k][1]), 1e-9);  // the locked toes
      const Matrix3d rebuilt = (Eigen::AngleAxisd(qj, sj) * Eigen::AngleAxisd(qi, si0)).toRotationMatrix();
      const auto& p = poses.rows[k];
      const Matrix3d saved = Eigen::Quaterniond(p[e0], p[e0 + 1], p[e0 + 2], p[e0 + 3]).normalized().toRotationMatrix();
      // the angle of the rotation between them: the constraints' error (‖Φ‖ ~ 1e-9)
      worst = std::max(worst, Eigen::AngleAxisd(rebuilt.transpose() * saved).angle());
      // the angles by another route: s_i now, projected normal to s_j, against s_i0
      const Vector3d si(p[csi], p[csi + 1], p[csi + 2]);
      const Vector3d a = si0 - sj * sj.dot(si0), b = si - sj * sj.dot(si);
      const double qj_here = std::atan2(sj.dot(a.cross(b)), a.dot(b));
      const Eigen::AngleAxisd rest(Eigen::AngleAxisd(-qj_here, sj).toRotationMatrix() * saved);
      const double qi_here = rest.angle() * (rest.axis().dot(si0) >= 0 ? 1.0 : -1.0);
      worst_angle = std::max({worst_angle, std::abs(qj_here - qj), std::abs(qi_here - qi)});
    }
    std::printf("%s: max |angle from the .mot - angle from the poses| = %.3e rad; rebuilt pose vs saved: %.3e rad\n", id,
                worst_angle, worst);
    EXPECT_LT(worst_angle, 1e-9) << id;
    EXPECT_LT(worst, 1e-8) << id;
    // rates: central differences of the angles (report step 1 ms; error O(h²) of a smooth motion)
    const double h = ts.rows[1][0] - ts.rows[0][0];
    double worst_rate = 0.0, scale = 0.0;
    for (size_t k = 1; k + 1 < ts.rows.size(); ++k)
      for (const char* a : {"j", "i"}) {
        const int ca = ts.col(std::string("ankle.angle_") + a + "_deg"), cr = ts.col(std::string("ankle.rate_") + a + "_deg_s");
        const double fd = (ts.rows[k + 1][ca] - ts.rows[k - 1][ca]) / (2 * h);
        worst_rate = std::max(worst_rate, std::abs(fd - ts.rows[k][cr]));
        scale = std::max(scale, std::abs(ts.rows[k][cr]));
      }
    std::printf("%s: max |rate - central difference| = %.3e deg/s of rates up to %.1f deg/s\n", id, worst_rate, scale);
    EXPECT_LT(worst_rate, 1e-3 * scale) << id;
    EXPECT_GT(scale, 10.0);  // the foot swings
  }
}

}  // namespace

namespace {
// a block sliding on an inclined rail (prismatic) and a sleeve sliding and turning on an inclined
// rod (cylindrical), both under gravity from an initial velocity (and, for the sleeve, spin)
const char* kSlidingModel = R"({
 "name": "sliders", "gravity_m_s2": [0, 0, -9.81], "observe": "block",
 "bodies": [
  {"name": "base", "mass_kg": 10, "inertia_kg_m2": [1, 1, 1], "position_m": [0, 0, 0], "euler_parameters": [1, 0, 0, 0]},
  {"name": "block", "mass_kg": 1, "inertia_kg_m2": [0.01, 0.02, 0.03], "position_m": [0.2, 0, 0.5], "euler_parameters": [1, 0, 0, 0],
   "velocity_m_s": [0.48, 0, 0.64]},
  {"name": "sleeve", "mass_kg": 2, "inertia_kg_m2": [0.02, 0.02, 0.01], "position_m": [-0.3, 0.1, 0.4], "euler_parameters": [1, 0, 0, 0],
   "velocity_m_s": [0, 0.8, 0.6], "angular_velocity_rad_s": [0, 2.4, 1.8]}
 ],
 "joints": [
  {"name": "fix", "type": "ground_fixed", "body": "base"},
  {"name": "rail", "type": "prismatic", "body_i": "block", "body_j": "base", "point_m": [0.2, 0, 0.5], "axis": [0.6, 0, 0.8]},
  {"name": "rod", "type": "cylindrical", "body_i": "sleeve", "body_j": "base", "point_m": [-0.3, 0.1, 0.4], "axis": [0, 0.8, 0.6]}
 ],
 "forces": [{"name": "gravity", "type": "gravity"}]
})";
}  // namespace

// prismatic and cylindrical joints report their coordinates and rates: the translation along the
// axis equals the body's displacement along it from the saved poses, the cylindrical joint's turn
// equals the angle of the body's saved rotation about the axis, both within 1e-9, and each rate is
// its coordinate's time derivative (central differences); the .mot carries them by name (a
// prismatic joint's "<joint>", a cylindrical one's "<joint>" turn and "<joint>_translation")
TEST(JointCoordinates, SlidingJointsReportTheirTranslationTurnAndRates) {
  const fs::path dir = fs::temp_directory_path() / ("talus-sliders-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  talus::io::write_file(dir / "sliders.json", kSlidingModel);
  talus::io::write_file(dir / "exp.json", R"({"name": "sliders", "model": "sliders.json", "defaults": {"horizon_s": 1.0, "report_step_s": 0.001},
    "studies": [{"id": "s", "title": "s", "cases": [{"id": "free"}]}]})");
  const auto ex = talus::runner::load_experiment(dir / "exp.json");
  talus::runner::CaseSpec spec = *ex.all_cases().front();
  const auto r = talus::runner::run_case(spec, ex.model_doc, true, spec.horizon_s);
  ASSERT_TRUE(r.ok) << r.error;
  const Table ts = csv(r.timeseries_csv, ',');
  const Table poses = csv(r.poses_csv, ',');
  const std::string mot = r.coordinates_mot;
  const Table m = csv(mot.substr(mot.find("endheader\n") + 10), '\t');
  EXPECT_EQ(m.cols, (std::vector<std::string>{"time", "rail", "rod", "rod_translation"}));
  const Vector3d a_rail(0.6, 0, 0.8), a_rod(0, 0.8, 0.6);
  auto pos = [&](size_t k, const char* body) {
    const int c = poses.col(std::string(body) + ".x");
    return Vector3d(poses.rows[k][c], poses.rows[k][c + 1], poses.rows[k][c + 2]);
  };
  auto rot = [&](size_t k, const char* body) {
    const int c = poses.col(std::string(body) + ".e0");
    const auto& p = poses.rows[k];
    return Eigen::Quaterniond(p[c], p[c + 1], p[c + 2], p[c + 3]).normalized().toRotationMatrix();
  };
  double worst = 0.0, moved = 0.0, turned = 0.0;
  const Vector3d u = a_rod.unitOrthogonal();
  for (size_t k = 0; k < ts.rows.size(); ++k) {
    const double rail = (pos(k, "block") - pos(0, "block")).dot(a_rail), rod_t = (pos(k, "sleeve") - pos(0, "sleeve")).dot(a_rod);
    const Vector3d ru = rot(k, "sleeve") * rot(0, "sleeve").transpose() * u;
    const double turn = std::atan2(a_rod.dot(u.cross(ru)), u.dot(ru)) / kDeg;
    worst = std::max({worst, std::abs(ts.rows[k][ts.col("rail.translation_m")] - rail), std::abs(ts.rows[k][ts.col("rod.translation_m")] - rod_t),
                      std::abs(ts.rows[k][ts.col("rod.angle_deg")] - turn) * kDeg});
    moved = std::max(moved, std::abs(rail));
    turned = std::max(turned, std::abs(turn));
    EXPECT_EQ(m.rows[k][1], ts.rows[k][ts.col("rail.translation_m")]);
    EXPECT_EQ(m.rows[k][2], ts.rows[k][ts.col("rod.angle_deg")]);
    EXPECT_EQ(m.rows[k][3], ts.rows[k][ts.col("rod.translation_m")]);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(moved, 0.1);
  EXPECT_GT(turned, 30.0);
  const double h = ts.rows[1][0] - ts.rows[0][0];
  double worst_rate = 0.0;
  for (size_t k = 1; k + 1 < ts.rows.size(); ++k)
    for (const auto& [c, rc] : std::vector<std::pair<std::string, std::string>>{
             {"rail.translation_m", "rail.rate_m_s"}, {"rod.translation_m", "rod.rate_m_s"}, {"rod.angle_deg", "rod.rate_deg_s"}}) {
      const double fd = (ts.rows[k + 1][ts.col(c)] - ts.rows[k - 1][ts.col(c)]) / (2 * h);
      const double v = ts.rows[k][ts.col(rc)];
      worst_rate = std::max(worst_rate, std::abs(fd - v) / std::max(1.0, std::abs(v)));
    }
  std::printf("sliding joints: coordinates vs poses %.3e, rates vs central differences %.3e (relative); moved %.3f m, turned %.1f deg\n", worst,
              worst_rate, moved, turned);
  EXPECT_LT(worst_rate, 1e-4);
  fs::remove_all(dir);
}
