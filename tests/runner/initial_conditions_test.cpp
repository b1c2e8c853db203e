// Initial conditions that hold: an initial velocity the joints forbid is projected onto D v = 0
// (the run's max ‖Φ‖ stays below 1e-8, the change is reported per body), and a model whose joints
// admit no assembly is refused with exit 65 naming the joints. Joint angles and rates the file
// gives are held: in a closed loop the other joints follow them (checked against a hand-solved
// four-bar), and rates no motion has are refused.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/assembly.h"
#include "core/math.h"
#include "io/io.h"
#include "runner/model.h"
#include "runner/simulate.h"

namespace talus::runner {
namespace {

namespace fs = std::filesystem;

// a double pendulum of two rods on spherical joints hanging from a fixed base; the lower rod is
// given a velocity along itself, which the joints forbid
const char* kPendulum = R"({
  "name": "double pendulum", "gravity_m_s2": [0, 0, -9.81], "observe": "rod2",
  "bodies": [
    {"name": "base", "mass_kg": 1, "inertia_kg_m2": [0.01, 0.01, 0.01], "position_m": [0, 0, 0], "euler_parameters": [1, 0, 0, 0]},
    {"name": "rod1", "mass_kg": 1, "inertia_kg_m2": [0.0084, 0.0084, 0.0002], "position_m": [0.1, 0, -0.1],
     "euler_parameters": [0.9238795325112867, 0, 0.3826834323650898, 0], "length_m": 0.2828},
    {"name": "rod2", "mass_kg": 1, "inertia_kg_m2": [0.0084, 0.0084, 0.0002], "position_m": [0.3, 0, -0.2],
     "euler_parameters": [1, 0, 0, 0], "length_m": 0.2, "velocity_m_s": [0.0, 0.5, -1.0]}],
  "joints": [
    {"name": "base_fixed", "type": "ground_fixed", "body": "base"},
    {"name": "shoulder", "type": "spherical", "body_i": "rod1", "body_j": "base", "point_m": [0, 0, 0]},
    {"name": "elbow", "type": "spherical", "body_i": "rod2", "body_j": "rod1", "point_m": [0.2, 0, -0.2]}],
  "forces": [{"name": "gravity", "type": "gravity"}]
})";

TEST(InitialConditions, AForbiddenInitialVelocityIsProjectedAndReported) {
  const io::JsonDoc doc = io::JsonDoc::parse(kPendulum, "pendulum.json");
  CaseSpec c;
  c.study = "ic";
  c.id = "pendulum";
  c.horizon_s = 1.0;
  c.report_step_s = 0.01;
  c.model = doc.root();
  const CaseResult r = run_case(c, doc, true, 1.0);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(r.max_constraint_norm, 1e-8);
  ASSERT_FALSE(r.initial_assembly.is_null());
  const json& v = r.initial_assembly["velocities"];
  EXPECT_GT(v["Dv_before"].get<double>(), 0.1);
  EXPECT_LT(v["Dv_after"].get<double>(), 1e-12);
  EXPECT_GT(r.initial_assembly["bodies"]["rod2"]["velocity_change_m_s"].get<double>(), 0.1);
  EXPECT_LT(r.initial_assembly["bodies"]["base"]["velocity_change_m_s"].get<double>(), 1e-12);  // the fixed base stays
  EXPECT_TRUE(r.model.contains("initial_assembly"));
}

TEST(InitialConditions, APositionMismatchIsAssembled) {
  json m = json::parse(kPendulum);
  m["joints"][2]["point_i_m"] = {0.21, 0.01, -0.19};  // the elbow on rod2 is 17 mm away from rod1's
  m["bodies"][2].erase("velocity_m_s");
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "pendulum.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model);
  const json& a = model->initial_assembly;
  EXPECT_GT(a["positions"]["phi_before"].get<double>(), 0.01);
  EXPECT_LT(a["positions"]["phi_after"].get<double>(), 1e-12);
  EXPECT_GT(a["bodies"]["rod2"]["moved_m"].get<double>(), 0.001);
  EXPECT_LT(a["bodies"]["base"]["moved_m"].get<double>(), 1e-12);
}

TEST(InitialConditions, NoAssemblyExitsWith65NamingTheJoints) {
  json m = json::parse(kPendulum);
  // the shoulder's two ends 0.5 m apart on two fixed bodies: no assembly exists
  m["joints"].push_back({{"name", "rod1_fixed"}, {"type", "ground_fixed"}, {"body", "rod1"}});
  m["joints"][1]["point_i_m"] = {0.5, 0, 0};
  const fs::path dir = fs::temp_directory_path() / ("talus-ic-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.json") << m.dump(2);
  std::ofstream(dir / "exp.json") << R"({"name": "ic", "model": "model.json", "defaults": {"horizon_s": 0.1, "report_step_s": 0.01},
    "studies": [{"id": "s", "title": "s", "cases": [{"id": "c", "label": "c"}]}]})";
  const std::string cmd = std::string(TALUS_BINARY) + " run " + (dir / "exp.json").string() + " --out " +
                          (dir / "out").string() + " --no-render --no-cost > " + (dir / "log.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 65);
  const std::string log = io::read_file(dir / "log.txt");
  EXPECT_NE(log.find("model.json"), std::string::npos) << log;
  EXPECT_NE(log.find("shoulder"), std::string::npos) << log;
  EXPECT_NE(log.find("no"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(InitialConditions, ARevoluteJointsInitialAngleAndRateTurnWhatHangsOnIt) {
  json m = json::parse(kPendulum);
  m["bodies"][2].erase("velocity_m_s");
  m["bodies"][1]["euler_parameters"] = {1, 0, 0, 0};  // rod1 along x from the shoulder to the elbow
  m["bodies"][1]["position_m"] = {0.1, 0, 0};
  m["bodies"][2]["position_m"] = {0.3, 0, 0};
  m["joints"][1] = {{"name", "shoulder"}, {"type", "revolute"}, {"body_i", "rod1"}, {"body_j", "base"}, {"point_m", {0, 0, 0}},
                    {"axis", {0, 1, 0}}, {"initial_angle_deg", 30.0}, {"initial_rate_rad_s", 2.0}};
  m["joints"][2]["point_m"] = {0.2, 0, 0};
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "pendulum.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model);
  Eigen::VectorXd q, v;
  model->system->initial_coordinates(q, v);
  // a turn of 30° about +y takes +x towards -z: rod2's centre (0.3, 0, 0) goes to (0.3 cos 30°, 0, -0.3 sin 30°)
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  EXPECT_NEAR((q.segment<3>(14) - Eigen::Vector3d(0.3 * c, 0, -0.3 * s)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((q.segment<3>(7) - Eigen::Vector3d(0.1 * c, 0, -0.1 * s)).norm(), 0.0, 1e-15);
  // the rate: ω = 2 ŷ on both, v = ω × r
  EXPECT_NEAR((v.segment<3>(15) - Eigen::Vector3d(0, 2, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((v.segment<3>(12) - Eigen::Vector3d(0, 2, 0).cross(Eigen::Vector3d(0.3 * c, 0, -0.3 * s))).norm(), 0.0, 1e-15);
  // a consistent state: nothing to assemble or project; the base does not move
  EXPECT_TRUE(model->initial_assembly.is_null()) << model->initial_assembly.dump();
  EXPECT_EQ(q.segment<3>(0), Eigen::Vector3d::Zero());
}

TEST(InitialConditions, AUniversalJointsInitialAnglesAndRatesTurnWhatHangsOnIt) {
  json m = json::parse(kPendulum);
  m["bodies"][2].erase("velocity_m_s");
  m["bodies"][1]["euler_parameters"] = {1, 0, 0, 0};  // rod1 along x from the shoulder to the elbow
  m["bodies"][1]["position_m"] = {0.1, 0, 0};
  m["bodies"][2]["position_m"] = {0.3, 0, 0};
  // s_j = y fixed in the base, s_i = z fixed in rod1: first 30° about s_i, then 45° about s_j
  m["joints"][1] = {{"name", "shoulder"}, {"type", "universal"}, {"body_i", "rod1"}, {"body_j", "base"}, {"point_j_m", {0, 0, 0}},
                    {"axis_j", {0, 1, 0}}, {"axis_i", {0, 0, 1}}, {"initial_angle_i_deg", 30.0}, {"initial_angle_j_deg", 45.0},
                    {"initial_rate_i_rad_s", 1.0}, {"initial_rate_j_rad_s", 2.0}};
  m["joints"][2]["point_m"] = {0.2, 0, 0};
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "pendulum.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model) << (errors.empty() ? "" : errors.messages()[0]);
  Eigen::VectorXd q, v;
  model->system->initial_coordinates(q, v);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  // both rods turned rigidly about the joint centre (the origin) by Rot(s_j, 45°) Rot(s_i, 30°)
  EXPECT_NEAR((q.segment<3>(14) - R * Eigen::Vector3d(0.3, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((q.segment<3>(7) - R * Eigen::Vector3d(0.1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((core::rotation_from_euler(q.segment<4>(10)) - R).norm(), 0.0, 1e-14);
  // ω = 2 s_j + 1 s_i, s_i as turned (R z), on both rods; v = ω × r
  const Eigen::Vector3d w = 2 * Eigen::Vector3d::UnitY() + R * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((v.segment<3>(9) - w).norm(), 0.0, 1e-14);
  EXPECT_NEAR((v.segment<3>(15) - w).norm(), 0.0, 1e-14);
  EXPECT_NEAR((v.segment<3>(12) - w.cross(R * Eigen::Vector3d(0.3, 0, 0))).norm(), 0.0, 1e-14);
  // the joint keeps s_i ⊥ s_j and the centres together: nothing to assemble or project
  EXPECT_TRUE(model->initial_assembly.is_null()) << model->initial_assembly.dump();
}

// body_i on the grounded side (the fixed base): the other side turns by the inverse motion, so the
// base stays put and the relative pose and rates are the ones the file gives
TEST(InitialConditions, AnInitialAngleWhoseBodyIIsGroundedTurnsTheOtherSide) {
  json m = json::parse(kPendulum);
  m["bodies"][2].erase("velocity_m_s");
  m["bodies"][1]["euler_parameters"] = {1, 0, 0, 0};
  m["bodies"][1]["position_m"] = {0.1, 0, 0};
  m["bodies"][2]["position_m"] = {0.3, 0, 0};
  m["joints"][1] = {{"name", "shoulder"}, {"type", "revolute"}, {"body_i", "base"}, {"body_j", "rod1"}, {"point_m", {0, 0, 0}},
                    {"axis", {0, 1, 0}}, {"initial_angle_deg", 30.0}, {"initial_rate_rad_s", 2.0}};
  m["joints"][2]["point_m"] = {0.2, 0, 0};
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "pendulum.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model);
  Eigen::VectorXd q, v;
  model->system->initial_coordinates(q, v);
  // the base turned +30° about y relative to rod1 is rod1 turned -30°: +x goes towards +z
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  EXPECT_NEAR((q.segment<3>(14) - Eigen::Vector3d(0.3 * c, 0, 0.3 * s)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((q.segment<3>(7) - Eigen::Vector3d(0.1 * c, 0, 0.1 * s)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((v.segment<3>(15) - Eigen::Vector3d(0, -2, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((v.segment<3>(12) - Eigen::Vector3d(0, -2, 0).cross(Eigen::Vector3d(0.3 * c, 0, 0.3 * s))).norm(), 0.0, 1e-15);
  EXPECT_TRUE(model->initial_assembly.is_null()) << model->initial_assembly.dump();
  EXPECT_EQ(q.segment<3>(0), Eigen::Vector3d::Zero());
  EXPECT_EQ(q.segment<4>(3), Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_EQ(v.head(6).norm(), 0.0);

  // the universal joint: rod1's side moves by the inverse of Rot(s_j, 45°) Rot(s_i, 30°), s_i = z in
  // the base, s_j = y in rod1; the relative rate of the base, 1 s_i + 2 s_j (s_j as turned), is
  // minus rod1's
  m["joints"][1] = {{"name", "shoulder"}, {"type", "universal"}, {"body_i", "base"}, {"body_j", "rod1"}, {"point_j_m", {0, 0, 0}},
                    {"axis_i", {0, 0, 1}}, {"axis_j", {0, 1, 0}}, {"initial_angle_i_deg", 30.0}, {"initial_angle_j_deg", 45.0},
                    {"initial_rate_i_rad_s", 1.0}, {"initial_rate_j_rad_s", 2.0}};
  const io::JsonDoc doc2 = io::JsonDoc::parse(m.dump(), "pendulum.json");
  auto model2 = build_model(doc2, doc2.root(), errors);
  ASSERT_TRUE(model2) << (errors.empty() ? "" : errors.messages()[0]);
  model2->system->initial_coordinates(q, v);
  const Eigen::Matrix3d Ri = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rj = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rinv = (Rj * Ri).transpose();
  EXPECT_NEAR((q.segment<3>(14) - Rinv * Eigen::Vector3d(0.3, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((core::rotation_from_euler(q.segment<4>(10)) - Rinv).norm(), 0.0, 1e-14);
  const Eigen::Vector3d w = -(Eigen::Vector3d::UnitZ() + 2 * Ri.transpose() * Eigen::Vector3d::UnitY());
  EXPECT_NEAR((v.segment<3>(9) - w).norm(), 0.0, 1e-14);
  EXPECT_NEAR((v.segment<3>(15) - w).norm(), 0.0, 1e-14);
  EXPECT_NEAR((v.segment<3>(12) - w.cross(Rinv * Eigen::Vector3d(0.3, 0, 0))).norm(), 0.0, 1e-14);
  EXPECT_TRUE(model2->initial_assembly.is_null()) << model2->initial_assembly.dump();
  EXPECT_EQ(q.segment<3>(0), Eigen::Vector3d::Zero());
}

TEST(InitialConditions, AConstraintNormAboveTheFilesToleranceFailsTheCaseWithExit2) {
  json m = json::parse(kPendulum);
  m["constraint_tolerance_m"] = 1e-17;  // below what the integration holds
  const fs::path dir = fs::temp_directory_path() / ("talus-tol-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.json") << m.dump(2);
  std::ofstream(dir / "exp.json") << R"({"name": "tol", "model": "model.json", "defaults": {"horizon_s": 0.2, "report_step_s": 0.01},
    "studies": [{"id": "s", "title": "s", "cases": [{"id": "c", "label": "c"}]}]})";
  const std::string cmd = std::string(TALUS_BINARY) + " run " + (dir / "exp.json").string() + " --out " +
                          (dir / "out").string() + " --no-render --no-cost > " + (dir / "log.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2) << io::read_file(dir / "log.txt");
  const json manifest = json::parse(io::read_file(dir / "out/manifest.json"));
  ASSERT_EQ(manifest["cases"].size(), 1u);
  EXPECT_EQ(manifest["cases"][0]["status"], "failed");
  EXPECT_NE(manifest["cases"][0]["error"].get<std::string>().find("constraint_tolerance_m"), std::string::npos);
  // the default tolerance (1e-6 of the model's size) lets the same model run
  m.erase("constraint_tolerance_m");
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "pendulum.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model);
  EXPECT_GT(model->constraint_tolerance, 1e-7);
  EXPECT_LT(model->constraint_tolerance, 1e-6);
  fs::remove_all(dir);
}

// A planar four-bar, a closed loop of one degree of freedom: frame (held by the ground), crank,
// coupler and rocker on four hinges about y. In the x-z plane A = (0, 0), B = (0.05, 0.1),
// C = (0.3, 0.2), D = (0.3, 0).
const char* kFourBar = R"({
  "name": "four-bar", "gravity_m_s2": [0, 0, -9.81], "observe": "coupler",
  "bodies": [
    {"name": "frame", "mass_kg": 5, "inertia_kg_m2": [0.01, 0.01, 0.01], "position_m": [0.15, 0, 0], "euler_parameters": [1, 0, 0, 0]},
    {"name": "crank", "mass_kg": 0.3, "inertia_kg_m2": [0.0003, 0.0003, 0.00002], "position_m": [0.025, 0, 0.05], "euler_parameters": [1, 0, 0, 0]},
    {"name": "coupler", "mass_kg": 0.6, "inertia_kg_m2": [0.0036, 0.0036, 0.0001], "position_m": [0.175, 0, 0.15], "euler_parameters": [1, 0, 0, 0]},
    {"name": "rocker", "mass_kg": 0.4, "inertia_kg_m2": [0.0013, 0.0013, 0.00005], "position_m": [0.3, 0, 0.1], "euler_parameters": [1, 0, 0, 0]}],
  "joints": [
    {"name": "hold", "type": "ground_fixed", "body": "frame"},
    {"name": "A", "type": "revolute", "body_i": "crank", "body_j": "frame", "point_m": [0, 0, 0], "axis": [0, 1, 0]},
    {"name": "B", "type": "revolute", "body_i": "crank", "body_j": "coupler", "point_m": [0.05, 0, 0.1], "axis": [0, 1, 0]},
    {"name": "C", "type": "revolute", "body_i": "coupler", "body_j": "rocker", "point_m": [0.3, 0, 0.2], "axis": [0, 1, 0]},
    {"name": "D", "type": "revolute", "body_i": "rocker", "body_j": "frame", "point_m": [0.3, 0, 0], "axis": [0, 1, 0]}],
  "forces": [{"name": "gravity", "type": "gravity"}]
})";

// a body's angular rate about y and the global position of a point given at the file's
// configuration (bodies start unrotated there)
double rate_y(const Eigen::VectorXd& v, int k) { return v(6 * k + 4); }
Eigen::Vector3d moved(const Eigen::VectorXd& q, const Eigen::VectorXd& q0, int k, const Eigen::Vector3d& p) {
  return q.segment<3>(7 * k) + core::rotation_from_euler(q.segment<4>(7 * k + 3)) * (p - q0.segment<3>(7 * k));
}

// the crank's rate is the file's; the coupler and the rocker follow as the loop's velocity
// equations say (solved here by hand in the plane: v_C = v_B + ω_c ŷ × (C - B) = ω_r ŷ × (C - D),
// ŷ × (x, 0, z) = (z, 0, -x)), where the smallest change would have altered the crank's rate too
TEST(InitialConditions, AGivenRateInAClosedLoopIsHeldAndTheOtherJointsFollow) {
  json m = json::parse(kFourBar);
  m["joints"][1]["initial_rate_rad_s"] = 3.0;
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "fourbar.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model) << (errors.empty() ? "" : errors.messages()[0]);
  Eigen::VectorXd q, v;
  model->system->initial_coordinates(q, v);
  const double w2 = 3.0;  // the crank relative to the (fixed) frame
  EXPECT_NEAR(rate_y(v, 1) - rate_y(v, 0), w2, 1e-12);
  EXPECT_NEAR(rate_y(v, 0), 0.0, 1e-12);
  // B - A = (0.05, 0.1), C - B = (0.25, 0.1), C - D = (0, 0.2): v_B = w2 (0.1, -0.05);
  // x: 0.1 w2 + 0.1 w_c = 0.2 w_r, z: -0.05 w2 - 0.25 w_c = 0
  const double wc = -0.05 * w2 / 0.25, wr = (0.1 * w2 + 0.1 * wc) / 0.2;
  EXPECT_NEAR(rate_y(v, 2), wc, 1e-12);
  EXPECT_NEAR(rate_y(v, 3), wr, 1e-12);
  const json& a = model->initial_assembly;
  ASSERT_FALSE(a.is_null());
  EXPECT_EQ(a["held_joints"], json::array({"A"}));
  EXPECT_LT(a["velocities"]["Dv_after"].get<double>(), 1e-12);
  EXPECT_LT(a["bodies"]["crank"]["angular_velocity_change_rad_s"].get<double>(), 1e-12);
}

// the crank turned by 20°: the assembly closes the loop by moving the coupler and the rocker, the
// crank's angle stays; C lands where the circles about B' (radius |BC|) and D (radius |DC|) meet
TEST(InitialConditions, AGivenAngleInAClosedLoopIsHeldByTheAssembly) {
  json m = json::parse(kFourBar);
  m["joints"][1]["initial_angle_deg"] = 20.0;
  m["joints"][1]["initial_rate_rad_s"] = -1.5;
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "fourbar.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_TRUE(model) << (errors.empty() ? "" : errors.messages()[0]);
  Eigen::VectorXd q, v, q0, v0;
  model->system->initial_coordinates(q, v);
  const json file = json::parse(kFourBar);
  q0.setZero(28);
  for (int k = 0; k < 4; ++k) q0.segment<3>(7 * k) = Eigen::Vector3d(file["bodies"][k]["position_m"][0], file["bodies"][k]["position_m"][1], file["bodies"][k]["position_m"][2]);
  const Eigen::Matrix3d R2 = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR((core::rotation_from_euler(q.segment<4>(10)) - R2).norm(), 0.0, 1e-12);  // the crank's angle held
  const Eigen::Vector3d B = R2 * Eigen::Vector3d(0.05, 0, 0.1), D(0.3, 0, 0);
  const double lbc = std::hypot(0.25, 0.1), ldc = 0.2;
  // circle intersection in the x-z plane, the branch nearer the file's C
  const Eigen::Vector3d BD = D - B;
  const double d = BD.norm(), along = (lbc * lbc - ldc * ldc + d * d) / (2 * d), off = std::sqrt(lbc * lbc - along * along);
  const Eigen::Vector3d e = BD / d, n = Eigen::Vector3d::UnitY().cross(e);
  Eigen::Vector3d C = B + along * e + off * n;
  if ((B + along * e - off * n - Eigen::Vector3d(0.3, 0, 0.2)).norm() < (C - Eigen::Vector3d(0.3, 0, 0.2)).norm()) C = B + along * e - off * n;
  EXPECT_NEAR((moved(q, q0, 2, Eigen::Vector3d(0.3, 0, 0.2)) - C).norm(), 0.0, 1e-10);
  EXPECT_NEAR((moved(q, q0, 3, Eigen::Vector3d(0.3, 0, 0.2)) - C).norm(), 0.0, 1e-10);
  EXPECT_NEAR((moved(q, q0, 2, Eigen::Vector3d(0.05, 0, 0.1)) - B).norm(), 0.0, 1e-10);
  EXPECT_NEAR(rate_y(v, 1) - rate_y(v, 0), -1.5, 1e-12);
  const json& a = model->initial_assembly;
  ASSERT_FALSE(a.is_null());
  EXPECT_LT(a["positions"]["phi_after"].get<double>(), 1e-12);
  EXPECT_LT(a["bodies"]["crank"]["turned_rad"].get<double>(), 1e-12);
  EXPECT_GT(a["bodies"]["rocker"]["turned_rad"].get<double>(), 0.05);
}

// two rates in a loop of one degree of freedom that do not fit its velocity equations
TEST(InitialConditions, RatesThatNoMotionHasAreRefusedNamingTheJoints) {
  json m = json::parse(kFourBar);
  m["joints"][1]["initial_rate_rad_s"] = 3.0;
  m["joints"][4]["initial_rate_rad_s"] = 3.0;  // the loop gives the rocker 1.2 rad/s relative to the frame, not 3
  const io::JsonDoc doc = io::JsonDoc::parse(m.dump(), "fourbar.json");
  Errors errors;
  auto model = build_model(doc, doc.root(), errors);
  ASSERT_FALSE(model);
  ASSERT_FALSE(errors.empty());
  const std::string msg = errors.messages()[0];
  EXPECT_NE(msg.find("fourbar.json:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("initial rates"), std::string::npos) << msg;
  EXPECT_NE(msg.find("A, D"), std::string::npos) << msg;
  // the rate the loop allows for D (rocker relative to the frame, from the test above: 1.2) is accepted
  m["joints"][4]["initial_rate_rad_s"] = 1.2;
  const io::JsonDoc doc2 = io::JsonDoc::parse(m.dump(), "fourbar.json");
  Errors errors2;
  EXPECT_TRUE(build_model(doc2, doc2.root(), errors2)) << (errors2.empty() ? "" : errors2.messages()[0]);
}

// a held rate of a universal joint is a component of ω_i - ω_j in the basis of its two axes, each
// turning with its own body, also where the axes are not orthogonal (the paper's are not)
TEST(InitialConditions, AUniversalJointsHeldRatesAreComponentsInTheBasisOfItsAxes) {
  core::HeldRotation h;
  h.body_i = 0;
  h.body_j = 1;
  const Eigen::Vector3d si = Eigen::Vector3d(0.3, 0.2, 1.0).normalized(), sj = Eigen::Vector3d(0.1, 1.0, 0.4).normalized();
  h.axes_local = {si, sj};
  h.carrier = {0, 1};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(14), v = Eigen::VectorXd::Zero(12);
  const Eigen::Quaterniond Ri(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond Rj(Eigen::AngleAxisd(-0.4, Eigen::Vector3d(0, 1, -1).normalized()));
  q.segment<4>(3) << Ri.w(), Ri.x(), Ri.y(), Ri.z();
  q.segment<4>(10) << Rj.w(), Rj.x(), Rj.y(), Rj.z();
  const Eigen::Vector3d wj(0.2, -0.1, 0.5);  // body j's own rate: only the relative one counts
  v.segment<3>(9) = wj;
  v.segment<3>(3) = wj + 0.7 * (Ri * si) - 1.3 * (Rj * sj);
  const Eigen::VectorXd w = core::held_rates(h, q, v);
  ASSERT_EQ(w.size(), 2);
  EXPECT_NEAR(w(0), 0.7, 1e-14);
  EXPECT_NEAR(w(1), -1.3, 1e-14);
}

}  // namespace
}  // namespace talus::runner
