// The MJCF export is checked by MuJoCo itself: the exported bone model (classical and modified
// universal joint) compiles with mj_loadXML, and 1 s of MuJoCo's RK4 at a 0.1-ms step puts the
// observed body's centre of mass within 1e-7 m of talus's (two formulations: talus's Cartesian
// coordinates with constraints, MuJoCo's joint coordinates of a kinematic tree). The import
// round trip: the exported file read back by `talus import mjcf` runs within 1e-9 m of the
// original. A model with what MJCF cannot carry (an enabled cone) is refused with the element's
// name unless --partial; an MJCF file with an actuator and a tendon is refused naming their lines.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "interop/mjcf.h"
#include "io/errors.h"
#include "io/io.h"
#include "runner/experiment.h"
#include "runner/model.h"
#include "runner/simulate.h"
#include "tests/runner/shell.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Eigen::Vector3d;

const fs::path kSource = TALUS_TEST_SOURCE_DIR;

std::vector<Vector3d> com_of(const std::string& csv) {
  std::vector<Vector3d> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    double v[4];
    const char* p = line.c_str();
    char* end = nullptr;
    for (double& x : v) {
      x = std::strtod(p, &end);
      p = end + 1;
    }
    out.emplace_back(v[1], v[2], v[3]);
  }
  return out;
}

const talus::runner::CaseSpec& paper_case(const talus::runner::Experiment& ex, const std::string& id) {
  for (const auto* c : ex.all_cases())
    if (c->dir() == id) return *c;
  throw std::runtime_error("no case " + id);
}

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / "talus-mjcf-test";
  fs::create_directories(d);
  return d;
}

// talus and MuJoCo on the same model for 1 s: the largest distance between the observed body's
// centre of mass at the report instants (every 1 ms)
double mujoco_vs_talus(const std::string& case_id, const std::string& experiment = "experiments/paper.json", int nv = 2,
                       double dt = 1e-4, double horizon_s = 1.0) {
  const auto ex = talus::runner::load_experiment(kSource / experiment);
  talus::runner::CaseSpec c = paper_case(ex, case_id);
  c.horizon_s = horizon_s;
  const auto res = talus::runner::run_case(c, ex.model_doc, true, c.horizon_s);
  EXPECT_TRUE(res.ok) << res.error;
  const std::vector<Vector3d> ref = com_of(res.timeseries_csv);

  const auto mj = talus::interop::export_mjcf(c.model, ex.model_doc.file(), false, dt);
  const fs::path xml = scratch() / (fs::path(case_id).filename().string() + ".xml");
  std::ofstream(xml) << mj.text;
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, err, sizeof err);
  EXPECT_NE(m, nullptr) << err;
  if (!m) return INFINITY;
  mjData* d = mj_makeData(m);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  const int foot = mj_name2id(m, mjOBJ_BODY, res.model.value("observe", "").c_str());
  EXPECT_GE(foot, 0);
  EXPECT_EQ(m->nv, nv);  // the bone model: the two hinges of the (modified) universal joint, the toes welded
  const int key = mj_name2id(m, mjOBJ_KEY, "initial");
  if (key >= 0) mj_resetDataKeyframe(m, d, key);
  mj_forward(m, d);
  double worst = 0.0;
  const int steps_per_report = static_cast<int>(std::lround(c.report_step_s / dt));
  for (size_t k = 0; k < ref.size(); ++k) {
    if (k > 0)
      for (int s = 0; s < steps_per_report; ++s) mj_step(m, d);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const Vector3d p(d->xipos[3 * foot], d->xipos[3 * foot + 1], d->xipos[3 * foot + 2]);
    worst = std::max(worst, (p - ref[k]).norm());
  }
  EXPECT_NEAR(d->time, horizon_s, 1e-9);
  mj_deleteData(d);
  mj_deleteModel(m);
  return worst;
}

TEST(Mjcf, MujocoAgreesWithTalusOnTheModifiedJoint) {
  const double dev = mujoco_vs_talus("free-motion/modified");
  std::printf("modified universal joint: max |COM talus - COM MuJoCo| over 1 s = %.3e m\n", dev);
  EXPECT_LT(dev, 1e-7);
}

TEST(Mjcf, MujocoAgreesWithTalusOnTheClassicalJoint) {
  const double dev = mujoco_vs_talus("free-motion/classical");
  std::printf("classical universal joint: max |COM talus - COM MuJoCo| over 1 s = %.3e m\n", dev);
  EXPECT_LT(dev, 1e-7);
}

// ball joints, and initial velocities as the keyframe's joint rates: the double pendulum example
// (its second rod starts with an angular velocity). It swings faster than the foot, so MuJoCo's RK4
// needs a smaller step: the difference falls like the step's fourth power, toward talus's solution.
TEST(Mjcf, MujocoAgreesWithTalusOnTheDoublePendulum) {
  const double coarse = mujoco_vs_talus("swing/free", "experiments/examples/double_pendulum.json", 6, 1e-4);
  const double fine = mujoco_vs_talus("swing/free", "experiments/examples/double_pendulum.json", 6, 2.5e-5);
  std::printf("double pendulum (ball joints, initial rates): max |COM talus - COM MuJoCo| over 1 s = %.3e m (RK4 0.1 ms), %.3e m (25 us)\n",
              coarse, fine);
  EXPECT_LT(fine, 1e-7);
  EXPECT_GT(coarse / fine, 8.0);  // 4^4 = 256 for MuJoCo's own error alone; talus's share is below it
}

// a slide joint and linear spring-dampers (spatial tendons between two sites): the IFToMM flyball
// governor (docs/benchmarks.md, A05), a tree whose coupler rods are stiff spring-dampers, for its
// whole 10 s. MuJoCo's explicit RK4 needs a small step for the dampers (4e4 N·s/m on a 3-kg
// slider); the slider's height s(t), the benchmark's reference quantity, from two engines
TEST(Mjcf, MujocoAgreesWithTalusOnTheFlyballGovernor) {
  const double dev = mujoco_vs_talus("benchmark/reference", "experiments/benchmarks/a05.json", 4, 1e-5, 10.0);
  std::printf("flyball governor (slide joint, spring-damper tendons): max |slider talus - slider MuJoCo| over 10 s = %.3e m\n", dev);
  EXPECT_LT(dev, 1e-6);
}

// MuJoCo's motion of a benchmark's observed body, as the claims A04-mujoco and A05-mujoco of
// experiments/benchmarks/a04.json and a05.json state it (docs/benchmarks.md): its centre of mass
// at t = 2, 4, 6, 8 and 10 s from MuJoCo's RK4 on the exported model. The test recomputes them and
// requires the experiments' numbers to be these (within 1e-12 m); with TALUS_WRITE_REFERENCE=1 it
// writes the claims into the experiment files instead.
std::vector<Vector3d> mujoco_com_at(const std::string& experiment, double dt, const std::vector<double>& times) {
  const auto ex = talus::runner::load_experiment(kSource / experiment);
  const talus::runner::CaseSpec& c = *ex.all_cases().front();
  const auto mj = talus::interop::export_mjcf(c.model, ex.model_doc.file(), false, dt);
  const fs::path xml = scratch() / (fs::path(experiment).stem().string() + "-reference.xml");
  std::ofstream(xml) << mj.text;
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, err, sizeof err);
  EXPECT_NE(m, nullptr) << err;
  std::vector<Vector3d> out;
  if (!m) return out;
  mjData* d = mj_makeData(m);
  const int key = mj_name2id(m, mjOBJ_KEY, "initial");
  if (key >= 0) mj_resetDataKeyframe(m, d, key);
  const int body = mj_name2id(m, mjOBJ_BODY, c.model.value("observe", "").c_str());
  EXPECT_GE(body, 0);
  long step = 0;
  for (double t : times) {
    const long target = std::lround(t / dt);
    for (; step < target; ++step) mj_step(m, d);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    out.emplace_back(d->xipos[3 * body], d->xipos[3 * body + 1], d->xipos[3 * body + 2]);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return out;
}

TEST(Mjcf, BenchmarkReferencesAreMujocosMotion) {
  const bool write = std::getenv("TALUS_WRITE_REFERENCE") != nullptr;
  const std::vector<double> times = {2, 4, 6, 8, 10};
  struct Ref {
    const char *file, *id, *what;
    double dt;
  };
  for (const Ref& r : {Ref{"experiments/benchmarks/a04.json", "A04-mujoco", "rod 3's centre of mass", 2e-5},
                       Ref{"experiments/benchmarks/a05.json", "A05-mujoco", "the slider's centre of mass (its height is s)", 1e-5}}) {
    const std::vector<Vector3d> ref = mujoco_com_at(r.file, r.dt, times);
    ASSERT_EQ(ref.size(), times.size());
    const fs::path path = kSource / r.file;
    // ordered: the file keeps its keys in their order
    nlohmann::ordered_json ex = nlohmann::ordered_json::parse(talus::io::read_file(path));
    const std::string case_id = ex["studies"][0]["id"].get<std::string>() + "/" + ex["studies"][0]["cases"][0]["id"].get<std::string>();
    nlohmann::ordered_json numbers = nlohmann::ordered_json::object(), errors = nlohmann::ordered_json::array(),
                           tests = nlohmann::ordered_json::array();
    const char* cols[3] = {"x", "y", "z"};
    for (size_t k = 0; k < times.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        char name[32];
        std::snprintf(name, sizeof name, "%s_%gs", cols[c], times[k]);
        numbers[name] = {{"metric", "value_at"}, {"case", case_id}, {"column", cols[c]}, {"time_s", times[k]}};
        numbers[std::string(name) + "_mujoco"] = ref[k](c);
        errors.push_back({{"metric", "abs"}, {"of", {{"metric", "difference"}, {"of", {name, std::string(name) + "_mujoco"}}}}});
        tests.push_back({{"test", "within"}, {"a", name}, {"b", std::string(name) + "_mujoco"}, {"tolerance", 1e-6}});
      }
    numbers["max_error_m"] = {{"metric", "max_of"}, {"of", errors}};
    char dt[32];
    std::snprintf(dt, sizeof dt, "%g", r.dt * 1e6);
    const nlohmann::ordered_json claim = {{"id", r.id},
                        {"statement", std::string("MuJoCo, a second engine, moves ") + r.what + " as talus does: within 1e-6 m at t = 2, 4, 6, 8 and 10 s " +
                                          "(the library's reference series is not shipped; docs/benchmarks.md)."},
                        {"detail", std::string("x, y, z of the observed body against MuJoCo 2.2.2's RK4 at ") + dt +
                                       " us on talus export mjcf of the model (numbers written by tests/interop/mjcf_test.cpp); max_error_m is the largest difference, m"},
                        {"numbers", numbers},
                        {"test", {{"test", "all"}, {"of", tests}}}};
    nlohmann::ordered_json kept = nlohmann::ordered_json::array();
    const nlohmann::ordered_json* old = nullptr;
    for (const auto& c : ex["claims"]) {
      if (c.value("id", "") == r.id) old = &c;
      else kept.push_back(c);
    }
    if (write) {
      kept.push_back(claim);
      ex["claims"] = kept;
      talus::io::write_file(path, ex.dump(1) + "\n");
      std::printf("%s: claim %s written\n", r.file, r.id);
      continue;
    }
    ASSERT_NE(old, nullptr) << r.file << " has no claim " << r.id << " (TALUS_WRITE_REFERENCE=1 writes it)";
    for (auto it = numbers.begin(); it != numbers.end(); ++it)
      if (it.value().is_number()) {
        ASSERT_TRUE((*old)["numbers"].contains(it.key())) << r.id << " " << it.key();
        EXPECT_NEAR((*old)["numbers"][it.key()].get<double>(), it.value().get<double>(), 1e-12) << r.id << " " << it.key();
      }
  }
}

// a closed loop: Bricard's mechanism (docs/benchmarks.md, A04), its revolute joint closing the loop
// as two <connect> equalities on its axis, which MuJoCo solves softly (a time constant of twice its
// step): the observed rod's centre of mass over the whole 10 s, from two engines, at two steps
TEST(Mjcf, MujocoAgreesWithTalusOnBricardsMechanism) {
  const double coarse = mujoco_vs_talus("benchmark/reference", "experiments/benchmarks/a04.json", 5, 8e-5, 10.0);
  const double fine = mujoco_vs_talus("benchmark/reference", "experiments/benchmarks/a04.json", 5, 2e-5, 10.0);
  std::printf("Bricard's mechanism (a loop closed by two connects): max |COM talus - COM MuJoCo| over 10 s = %.3e m (RK4 80 us), %.3e m (20 us)\n",
              coarse, fine);
  EXPECT_LT(fine, 1e-6);
  EXPECT_GT(coarse / fine, 4.0);  // MuJoCo's soft loop closes as its step (and time constant) falls, toward talus's motion
}

// export, import, run: the same motion
TEST(Mjcf, RoundTripRunsWithinANanometre) {
  // the bone model's two joints, and the flyball governor's slide joint and spring-dampers
  const std::pair<const char*, const char*> cases[] = {{"experiments/paper.json", "free-motion/modified"},
                                                       {"experiments/paper.json", "free-motion/classical"},
                                                       {"experiments/benchmarks/a05.json", "benchmark/reference"}};
  for (const auto& [file, id] : cases) {
    const auto ex = talus::runner::load_experiment(kSource / file);
    talus::runner::CaseSpec c = paper_case(ex, id);
    c.horizon_s = 1.0;
    const auto a = talus::runner::run_case(c, ex.model_doc, true, c.horizon_s);
    ASSERT_TRUE(a.ok) << a.error;
    const auto mj = talus::interop::export_mjcf(c.model, ex.model_doc.file(), false);
    const fs::path xml = scratch() / "roundtrip.xml";
    std::ofstream(xml) << mj.text;
    const auto imported = talus::interop::import_mjcf(xml, false);
    EXPECT_TRUE(imported.unmapped.empty());
    const std::string text = imported.model.dump(2);
    for (const auto& [rel, bytes] : imported.files) {  // the meshes, beside the model
      fs::create_directories((scratch() / rel).parent_path());
      talus::io::write_file(scratch() / rel, bytes);
    }
    const talus::io::JsonDoc doc = talus::io::JsonDoc::parse(text, (scratch() / "imported.json").string());
    talus::runner::CaseSpec c2 = c;
    c2.model = doc.root();
    const auto b = talus::runner::run_case(c2, doc, true, c2.horizon_s);
    ASSERT_TRUE(b.ok) << b.error;
    const auto pa = com_of(a.timeseries_csv), pb = com_of(b.timeseries_csv);
    ASSERT_EQ(pa.size(), pb.size());
    double worst = 0.0;
    for (size_t k = 0; k < pa.size(); ++k) worst = std::max(worst, (pa[k] - pb[k]).norm());
    std::printf("%s: export, import, run: max COM difference %.3e m\n", id, worst);
    EXPECT_LT(worst, 1e-9) << id;
  }
}

TEST(Mjcf, WhatMjcfCannotCarryIsNamedAndStopsTheExport) {
  const auto ex = talus::runner::load_experiment(kSource / "experiments/paper.json");
  const auto& c = paper_case(ex, "range-of-motion/modified");  // the cone is enabled
  try {
    talus::interop::export_mjcf(c.model, ex.model_doc.file(), false);
    ADD_FAILURE() << "exported a model with an enabled cone";
  } catch (const talus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("forces/ankle_rom: no MJCF mapping for the force type \"rom_cone\""), std::string::npos) << e.what();
  }
  const auto partial = talus::interop::export_mjcf(c.model, ex.model_doc.file(), true);
  ASSERT_EQ(partial.unmapped.size(), 1u);
  EXPECT_NE(partial.text.find("<mujoco"), std::string::npos);
}

TEST(Mjcf, ImportNamesTendonsAndActuatorsWithTheirLines) {
  const fs::path xml = scratch() / "unmappable.xml";
  std::ofstream(xml) << "<mujoco>\n"
                        "  <worldbody>\n"
                        "    <body name=\"a\" pos=\"0 0 1\">\n"
                        "      <joint name=\"h\" type=\"hinge\" axis=\"0 1 0\"/>\n"
                        "      <geom type=\"sphere\" size=\"0.1\" contype=\"0\" conaffinity=\"0\"/>\n"
                        "      <site name=\"s1\"/>\n"
                        "    </body>\n"
                        "    <site name=\"s0\" pos=\"0 0 2\"/>\n"
                        "  </worldbody>\n"
                        "  <tendon>\n"
                        "    <spatial name=\"rope\"><site site=\"s0\"/><site site=\"s1\"/></spatial>\n"
                        "  </tendon>\n"
                        "  <actuator>\n"
                        "    <motor name=\"m\" joint=\"h\"/>\n"
                        "  </actuator>\n"
                        "</mujoco>\n";
  try {
    talus::interop::import_mjcf(xml, false);
    ADD_FAILURE() << "imported a tendon and an actuator";
  } catch (const talus::ConfigError& e) {
    const std::string w = e.what();
    // the rope runs to a site of the world, which talus has no body for
    EXPECT_NE(w.find("unmappable.xml:11: <spatial name=\"rope\">: only a spatial tendon straight between two sites on bodies"), std::string::npos) << w;
    EXPECT_NE(w.find("unmappable.xml:14: <motor name=\"m\">: actuators"), std::string::npos) << w;
  }
  // with --partial, the rest comes over, the hinge to the world included (to a fixed body
  // "world"), and nothing else is silently dropped
  const auto r = talus::interop::import_mjcf(xml, true);
  EXPECT_EQ(r.unmapped.size(), 2u);
}

// A hand-written MJCF arm as MuJoCo's users write them: a shoulder hinge to the world with
// damping, an elbow hinge, a ball wrist, initial angles and rates in a keyframe. Imported, the
// joints to the world hang on a fixed body "world" and the damping is a joint_damper; talus's run
// of the imported model and MuJoCo's own RK4 of the original file give the same motion of the hand
// (at two MuJoCo steps, both within 1e-9 m; without the dampers the arm moves otherwise)
TEST(Mjcf, AnArmHingedToTheWorldWithDampingMovesAsInMujoco) {
  const fs::path xml = scratch() / "arm.xml";
  std::ofstream(xml) << R"(<mujoco model="arm">
  <option gravity="0 0 -9.81"><flag contact="disable"/></option>
  <worldbody>
    <body name="upper" pos="0 0 1">
      <joint name="shoulder" type="hinge" axis="0 1 0" damping="0.4"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="1.2"/>
      <body name="fore" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 0.6 0.8"/>
        <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.025" mass="0.8"/>
        <body name="hand" pos="0.25 0 0">
          <joint name="wrist" type="ball" damping="0.01"/>
          <geom type="box" pos="0.05 0 0" size="0.05 0.02 0.01" mass="0.3"/>
        </body>
      </body>
    </body>
  </worldbody>
  <keyframe><key name="initial" qpos="0.3 -0.5 0.9800666 0.1986693 0 0" qvel="1 2 0.5 -1 0.3"/></keyframe>
</mujoco>
)";
  const auto imported = talus::interop::import_mjcf(xml, false);
  ASSERT_TRUE(imported.unmapped.empty());
  const json& jm = imported.model;
  ASSERT_EQ(jm["bodies"].back()["name"], "world");
  EXPECT_EQ(jm["bodies"].back()["position_m"], json::array({0.0, 0.0, 1.0}));  // at the shoulder
  bool fixed = false, shoulder = false;
  for (const auto& j : jm["joints"]) {
    fixed = fixed || (j["type"] == "ground_fixed" && j["body"] == "world");
    shoulder = shoulder || (j["name"] == "shoulder" && j["body_j"] == "world" && j["type"] == "revolute");
  }
  EXPECT_TRUE(fixed && shoulder) << jm["joints"].dump();
  int dampers = 0;
  for (const auto& f : jm["forces"])
    if (f["type"] == "joint_damper") ++dampers;
  EXPECT_EQ(dampers, 2);
  EXPECT_EQ(jm["observe"], "upper");

  const std::string text = jm.dump(2);
  const talus::io::JsonDoc doc = talus::io::JsonDoc::parse(text, (scratch() / "arm.json").string());
  talus::runner::CaseSpec c;
  c.study = "arm";
  c.id = "imported";
  c.horizon_s = 1.0;
  c.report_step_s = 0.01;
  c.solver.rtol = c.solver.atol = 1e-12;
  c.model = doc.root();
  const auto res = talus::runner::run_case(c, doc, true, c.horizon_s);
  ASSERT_TRUE(res.ok) << res.error;
  ASSERT_TRUE(res.initial_assembly.is_null()) << "the imported state holds as it is: " << res.initial_assembly.dump();
  // the observed body (the first of the file, the upper arm): its centre of mass in both engines
  const std::vector<Vector3d> ref = com_of(res.timeseries_csv);
  auto mujoco = [&](double dt) {
    char err[1000] = "";
    mjModel* m = mj_loadXML(xml.c_str(), nullptr, err, sizeof err);
    EXPECT_NE(m, nullptr) << err;
    if (!m) return static_cast<double>(INFINITY);
    m->opt.integrator = mjINT_RK4;
    m->opt.timestep = dt;
    mjData* d = mj_makeData(m);
    mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "initial"));
    mj_forward(m, d);
    const int upper = mj_name2id(m, mjOBJ_BODY, "upper");
    double worst = 0.0;
    const int per = static_cast<int>(std::lround(0.01 / dt));
    for (size_t k = 0; k < ref.size(); ++k) {
      if (k > 0)
        for (int s = 0; s < per; ++s) mj_step(m, d);
      mj_kinematics(m, d);
      mj_comPos(m, d);
      worst = std::max(worst, (Vector3d(d->xipos[3 * upper], d->xipos[3 * upper + 1], d->xipos[3 * upper + 2]) - ref[k]).norm());
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    return worst;
  };
  const double coarse = mujoco(1e-4), fine = mujoco(5e-5);
  std::printf("arm hinged to the world, damped: max |COM talus - COM MuJoCo| over 1 s = %.3e m (RK4 0.1 ms), %.3e m (50 us)\n", coarse, fine);
  EXPECT_LT(coarse, 1e-9);
  EXPECT_LT(fine, 1e-9);
  // the damping matters: without the imported dampers talus's arm moves otherwise
  json undamped = jm;
  for (auto& f : undamped["forces"])
    if (f["type"] == "joint_damper") f["enabled"] = false;
  const talus::io::JsonDoc doc2 = talus::io::JsonDoc::parse(undamped.dump(2), (scratch() / "arm-undamped.json").string());
  talus::runner::CaseSpec c2 = c;
  c2.model = doc2.root();
  const auto res2 = talus::runner::run_case(c2, doc2, true, c2.horizon_s);
  ASSERT_TRUE(res2.ok) << res2.error;
  const std::vector<Vector3d> free_arm = com_of(res2.timeseries_csv);
  double apart = 0.0;
  for (size_t k = 0; k < ref.size(); ++k) apart = std::max(apart, (free_arm[k] - ref[k]).norm());
  EXPECT_GT(apart, 1e-3);
  // the motion is not trivial: the upper arm's centre of mass travels
  double travel = 0.0;
  for (const auto& p : ref) travel = std::max(travel, (p - ref[0]).norm());
  EXPECT_GT(travel, 0.05);
}

// what a joint carries that talus has no element for is named with its line, not dropped
TEST(Mjcf, JointStiffnessArmatureFrictionAndLimitsAreNamed) {
  const fs::path xml = scratch() / "joint-extras.xml";
  std::ofstream(xml) << R"(<mujoco>
  <option><flag contact="disable"/></option>
  <worldbody>
    <body name="a" pos="0 0 1">
      <joint name="h" type="hinge" axis="0 1 0" stiffness="2" armature="0.01" frictionloss="0.1" range="-30 30" limited="true"/>
      <geom type="sphere" size="0.1"/>
      <body name="b" pos="0 0 -0.3">
        <joint name="s" type="slide" axis="1 0 0" damping="3"/>
        <geom type="sphere" size="0.05"/>
      </body>
    </body>
  </worldbody>
</mujoco>
)";
  try {
    talus::interop::import_mjcf(xml, false);
    ADD_FAILURE() << "imported what talus cannot carry";
  } catch (const talus::ConfigError& e) {
    const std::string w = e.what();
    for (const char* what : {"joint-extras.xml:5: <joint name=\"h\"> of body \"a\": joint stiffness", "armature", "friction loss", "joint limits",
                             "joint-extras.xml:8: <joint name=\"s\"> of body \"b\": damping is imported only for a hinge or a ball"})
      EXPECT_NE(w.find(what), std::string::npos) << what << " in " << w;
  }
  const auto r = talus::interop::import_mjcf(xml, true);
  EXPECT_EQ(r.unmapped.size(), 5u);
}

// a mesh file's vertices as the file has them (assimp, no post-processing but triangulation)
std::vector<Vector3d> file_vertices(const std::string& file) {
  Assimp::Importer imp;
  const aiScene* sc = imp.ReadFile(file, aiProcess_Triangulate);
  EXPECT_NE(sc, nullptr) << file;
  std::vector<Vector3d> out;
  if (!sc) return out;
  for (unsigned m = 0; m < sc->mNumMeshes; ++m)
    for (unsigned k = 0; k < sc->mMeshes[m]->mNumVertices; ++k) {
      const aiVector3D& v = sc->mMeshes[m]->mVertices[k];
      out.emplace_back(v.x, v.y, v.z);
    }
  return out;
}

// what moves with a frame: each body's visuals in its frame, each joint's in the frame of its
// first point, first axis and second axis made perpendicular (docs/LAYOUT.md), computed here from
// the joint's attachments at the initial state; the MuJoCo body expected to carry them (a joint's:
// <joint>_link)
struct Owner {
  std::string name, mj_body;
  bool joint = false;
  Vector3d r;
  Eigen::Matrix3d A;
  json visuals;
};
std::vector<Owner> visual_owners(const talus::runner::Model& built, const Eigen::VectorXd& q) {
  std::vector<Owner> owners;
  const json& bodies = built.resolved["bodies"];
  std::vector<Vector3d> body_r;
  std::vector<Eigen::Matrix3d> body_A;
  for (size_t k = 0; k < bodies.size(); ++k) {
    const long o = static_cast<long>(k);
    body_r.push_back(q.segment<3>(7 * o));
    body_A.push_back(Eigen::Quaterniond(q(7 * o + 3), q(7 * o + 4), q(7 * o + 5), q(7 * o + 6)).normalized().toRotationMatrix());
    const std::string name = bodies[k]["name"].get<std::string>();
    owners.push_back({name, name, false, body_r.back(), body_A.back(), bodies[k].value("visuals", json::array())});
  }
  for (const json& j : built.resolved["joints"]) {
    if (!j.contains("visuals")) continue;
    const talus::core::Constraint* con = nullptr;
    for (const auto& c : built.system->constraints())
      if (c->name == j["name"].get<std::string>()) con = c.get();
    EXPECT_NE(con, nullptr);
    if (!con) continue;
    std::vector<Vector3d> points, axes;
    for (const auto& a : con->attachments()) {
      const size_t b = static_cast<size_t>(a.body);
      if (a.axis) axes.push_back(body_A[b] * a.local);
      else points.push_back(body_r[b] + body_A[b] * a.local);
    }
    EXPECT_TRUE(!points.empty() && axes.size() >= 2) << j["name"];
    if (points.empty() || axes.size() < 2) continue;
    Eigen::Matrix3d F;
    F.col(0) = axes[0].normalized();
    F.col(1) = (axes[1] - axes[1].dot(F.col(0)) * F.col(0)).normalized();
    F.col(2) = F.col(0).cross(F.col(1));
    const std::string name = j["name"].get<std::string>();
    owners.push_back({"joints/" + name, name + "_link", true, points[0], F, j["visuals"]});
  }
  return owners;
}

// every visual of the model becomes a geom that MuJoCo places where talus draws it: its world
// position and axes at the initial configuration (MuJoCo's forward kinematics of the nested
// bodies against talus's initial state), its half-sizes, and for a mesh the bounding box of its
// vertices (MuJoCo recentres a mesh at its centroid and moves the geom frame to compensate)
void geoms_match_visuals(const fs::path& model_file) {
  const talus::io::JsonDoc doc = talus::io::JsonDoc::load(model_file);
  talus::runner::Errors errors;
  const auto built = talus::runner::build_model(doc, doc.root(), errors);
  ASSERT_TRUE(built && errors.empty()) << model_file;
  Eigen::VectorXd q, v;
  built->system->initial_coordinates(q, v);
  const auto mj = talus::interop::export_mjcf(doc.root(), doc.file(), false, 1e-4, scratch());
  const fs::path xml = scratch() / (model_file.stem().string() + "-geoms.xml");
  std::ofstream(xml) << mj.text;
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  int meshes = 0, shapes = 0;
  const std::vector<Owner> owners = visual_owners(*built, q);
  int joint_visuals = 0;
  for (const Owner& ow : owners) joint_visuals += ow.joint ? static_cast<int>(ow.visuals.size()) : 0;
  for (const Owner& ow : owners) {
    const Vector3d& rb = ow.r;
    const Eigen::Matrix3d& Ab = ow.A;
    // the owner's geoms in their order (MuJoCo orders bodies depth first, talus as the file)
    const int bid = mj_name2id(m, mjOBJ_BODY, ow.mj_body.c_str());
    ASSERT_GE(bid, 0) << ow.mj_body;
    std::vector<int> own;
    for (int h = 0; h < m->ngeom; ++h)
      if (m->geom_bodyid[h] == bid) own.push_back(h);
    ASSERT_EQ(own.size(), ow.visuals.size()) << ow.mj_body;
    if (ow.joint) {
      double lightest = INFINITY;
      for (int b = 1; b < m->nbody; ++b)
        if (b != bid) lightest = std::min(lightest, m->body_mass[b]);
      EXPECT_LE(m->body_mass[bid], 1e-9 * lightest) << ow.mj_body << ": a joint's frame all but weightless";
    }
    for (size_t n = 0; n < own.size(); ++n) {
      const json& vis = ow.visuals[n];
      const int g = own[n];
      const Vector3d pos(vis["position_m"][0].get<double>(), vis["position_m"][1].get<double>(), vis["position_m"][2].get<double>());
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = vis["rotation"][static_cast<size_t>(r)][static_cast<size_t>(c)].get<double>();
      const Vector3d centre = rb + Ab * pos;
      const Eigen::Matrix3d axes = Ab * R;
      const Vector3d xpos(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      Eigen::Matrix3d xmat;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) xmat(r, c) = d->geom_xmat[9 * g + 3 * r + c];
      const double* size = m->geom_size + 3 * g;
      EXPECT_EQ(m->geom_contype[g], 0);
      EXPECT_EQ(m->geom_conaffinity[g], 0);
      if (vis.contains("mesh")) {
        ++meshes;
        ASSERT_EQ(m->geom_type[g], mjGEOM_MESH);
        Vector3d scale(1, 1, 1);
        if (vis.contains("scale")) scale = Vector3d(vis["scale"][0].get<double>(), vis["scale"][1].get<double>(), vis["scale"][2].get<double>());
        Vector3d lo = Vector3d::Constant(INFINITY), hi = -lo, mlo = lo, mhi = hi;
        for (const Vector3d& p : file_vertices(vis["mesh"].get<std::string>())) {
          const Vector3d w = centre + axes * scale.cwiseProduct(p);
          lo = lo.cwiseMin(w);
          hi = hi.cwiseMax(w);
        }
        const int mid = m->geom_dataid[g];
        for (int k2 = 0; k2 < m->mesh_vertnum[mid]; ++k2) {
          const float* mv = m->mesh_vert + 3 * (m->mesh_vertadr[mid] + k2);
          const Vector3d w = xpos + xmat * Vector3d(mv[0], mv[1], mv[2]);
          mlo = mlo.cwiseMin(w);
          mhi = mhi.cwiseMax(w);
        }
        EXPECT_LT((lo - mlo).norm() + (hi - mhi).norm(), 1e-5) << vis["mesh"] << ": talus " << lo.transpose() << " .. " << hi.transpose()
                                                                   << ", MuJoCo " << mlo.transpose() << " .. " << mhi.transpose();
      } else {
        ++shapes;
        const std::string shape = vis["shape"];
        EXPECT_LT((xpos - centre).norm(), 1e-12) << shape;
        if (shape == "box") {
          EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
          for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(2 * size[a], vis["size_m"][static_cast<size_t>(a)].get<double>());
          EXPECT_LT((xmat - axes).norm(), 1e-12);
        } else if (shape == "sphere") {
          EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE);
          EXPECT_DOUBLE_EQ(size[0], vis["radius_m"].get<double>());
        } else if (shape == "ellipsoid") {
          EXPECT_EQ(m->geom_type[g], mjGEOM_ELLIPSOID);
          for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(size[a], vis["semi_axes_m"][static_cast<size_t>(a)].get<double>());
          EXPECT_LT((xmat - axes).norm(), 1e-12);
        } else {  // a cylinder or capsule: radius, half of its cylinder's length, along its z
          EXPECT_EQ(m->geom_type[g], shape == "capsule" ? mjGEOM_CAPSULE : mjGEOM_CYLINDER);
          EXPECT_DOUBLE_EQ(size[0], vis["radius_m"].get<double>());
          EXPECT_DOUBLE_EQ(2 * size[1], vis["length_m"].get<double>());
          EXPECT_LT((xmat.col(2) - axes.col(2)).norm(), 1e-12);
        }
      }
    }
  }
  EXPECT_EQ(meshes + shapes, m->ngeom);
  std::printf("%s: %d geoms (%d meshes, %d primitives; %d of joints) where talus draws its visuals\n", model_file.filename().c_str(), m->ngeom,
              meshes, shapes, joint_visuals);
  mj_deleteData(d);
  mj_deleteModel(m);
}

// a model's visuals in the world at its initial state: per body, per visual, the shape (or
// "mesh"), centre, axes, sizes and, for a mesh, the bounding box of its file's vertices
struct WorldVisual {
  std::string shape;
  Vector3d centre, lo, hi;
  Eigen::Matrix3d axes;
  json sizes;
};
std::map<std::string, std::vector<WorldVisual>> world_visuals(const fs::path& model_file) {
  const talus::io::JsonDoc doc = talus::io::JsonDoc::load(model_file);
  talus::runner::Errors errors;
  const auto built = talus::runner::build_model(doc, doc.root(), errors);
  std::map<std::string, std::vector<WorldVisual>> out;
  EXPECT_TRUE(built && errors.empty()) << model_file;
  if (!built) return out;
  Eigen::VectorXd q, v;
  built->system->initial_coordinates(q, v);
  for (const Owner& ow : visual_owners(*built, q)) {
    const Vector3d& rb = ow.r;
    const Eigen::Matrix3d& Ab = ow.A;
    auto& list = out[ow.name];
    for (const json& vis : ow.visuals) {
      WorldVisual w;
      const Vector3d pos(vis["position_m"][0].get<double>(), vis["position_m"][1].get<double>(), vis["position_m"][2].get<double>());
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = vis["rotation"][static_cast<size_t>(r)][static_cast<size_t>(c)].get<double>();
      w.centre = rb + Ab * pos;
      w.axes = Ab * R;
      w.shape = vis.value("shape", "mesh");
      for (const char* key : {"size_m", "radius_m", "length_m", "semi_axes_m"})
        if (vis.contains(key)) w.sizes[key] = vis[key];
      if (vis.contains("colour")) w.sizes["colour"] = vis["colour"];
      if (vis.contains("mesh")) {
        Vector3d scale(1, 1, 1);
        if (vis.contains("scale")) scale = Vector3d(vis["scale"][0].get<double>(), vis["scale"][1].get<double>(), vis["scale"][2].get<double>());
        w.lo = Vector3d::Constant(INFINITY);
        w.hi = -w.lo;
        for (const Vector3d& p : file_vertices(vis["mesh"].get<std::string>())) {
          const Vector3d x = w.centre + w.axes * scale.cwiseProduct(p);
          w.lo = w.lo.cwiseMin(x);
          w.hi = w.hi.cwiseMax(x);
        }
      }
      list.push_back(w);
    }
  }
  return out;
}

// talus export mjcf, then talus import mjcf: the imported model draws every visual where the
// original does (the meshes as STL files MuJoCo compiled, written beside the model)
TEST(Mjcf, ImportedGeomsAreTheOriginalVisuals) {
  for (const char* model : {"experiments/models/foot_leg.json", "experiments/examples/models/crane.json"}) {
    const fs::path dir = scratch() / ("geoms-" + fs::path(model).stem().string());
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string T = TALUS_BINARY;
    auto o = talus::test::shell(T + " export mjcf " + (kSource / model).string() + " -o " + (dir / "m.xml").string());
    ASSERT_EQ(o.rc, 0) << o.output;
    o = talus::test::shell(T + " import mjcf " + (dir / "m.xml").string() + " -o " + (dir / "back.json").string());
    ASSERT_EQ(o.rc, 0) << o.output;
    // a second import does not overwrite the model or its meshes
    o = talus::test::shell(T + " import mjcf " + (dir / "m.xml").string() + " -o " + (dir / "back.json").string());
    EXPECT_EQ(o.rc, 73) << o.output;
    const auto a = world_visuals(kSource / model), b = world_visuals(dir / "back.json");
    ASSERT_EQ(a.size(), b.size());
    // the bone model's talus, a visual of its modified joint, comes back as the joint's
    if (fs::path(model).stem() == "foot_leg") {
      ASSERT_TRUE(a.count("joints/ankle") && b.count("joints/ankle"));
      EXPECT_EQ(b.at("joints/ankle").size(), 1u);
    }
    int meshes = 0, shapes = 0;
    for (const auto& [body, va] : a) {
      ASSERT_TRUE(b.count(body)) << body;
      const auto& vb = b.at(body);
      ASSERT_EQ(va.size(), vb.size()) << body;
      for (size_t k = 0; k < va.size(); ++k) {
        EXPECT_EQ(va[k].shape, vb[k].shape) << body << " " << k;
        if (va[k].shape == "mesh") {
          ++meshes;
          EXPECT_LT((va[k].lo - vb[k].lo).norm() + (va[k].hi - vb[k].hi).norm(), 1e-5) << body << " " << k;
        } else {
          ++shapes;
          EXPECT_LT((va[k].centre - vb[k].centre).norm(), 1e-12) << body << " " << k;
          const bool round = va[k].shape == "cylinder" || va[k].shape == "capsule";
          if (round) {
            EXPECT_LT((va[k].axes.col(2) - vb[k].axes.col(2)).norm(), 1e-12) << body << " " << k;
          } else if (va[k].shape != "sphere") {
            EXPECT_LT((va[k].axes - vb[k].axes).norm(), 1e-12) << body << " " << k;
          }
          for (auto it = va[k].sizes.begin(); it != va[k].sizes.end(); ++it) {
            if (it.key() == "colour") continue;
            EXPECT_EQ(vb[k].sizes.value(it.key(), json()), it.value()) << body << " " << it.key();
          }
        }
        EXPECT_EQ(va[k].sizes.value("colour", json()), vb[k].sizes.value("colour", json())) << body << " " << k;
      }
    }
    std::printf("%s: %d meshes and %d primitives back where they were\n", model, meshes, shapes);
  }
}

TEST(Mjcf, VisualsBecomeGeomsWhereTalusDrawsThem) {
  geoms_match_visuals(kSource / "experiments/models/foot_leg.json");           // bone meshes, scaled
  geoms_match_visuals(kSource / "experiments/examples/models/crane.json");     // box, cylinder, capsule, sphere, an OBJ mesh
}

// the command line: a file that exists is not overwritten
TEST(Mjcf, CommandLineDoesNotOverwrite) {
  const fs::path out = scratch() / "exists.xml";
  std::ofstream(out) << "keep\n";
  const auto r = talus::test::shell(std::string(TALUS_BINARY) + " export mjcf " +
                                    (kSource / "experiments/models/foot_leg.json").string() + " -o " + out.string());
  EXPECT_EQ(r.rc, 73) << r.output;
  EXPECT_EQ(talus::io::read_file(out), "keep\n");
  const auto ok = talus::test::shell(std::string(TALUS_BINARY) + " export mjcf " +
                                     (kSource / "experiments/models/foot_leg.json").string() + " -o " + out.string() + " --force");
  EXPECT_EQ(ok.rc, 0) << ok.output;
  EXPECT_NE(talus::io::read_file(out).find("<mujoco"), std::string::npos);
}

}  // namespace
