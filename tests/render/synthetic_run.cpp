#include "tests/render/synthetic_run.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <Eigen/Dense>

namespace talus::render::synthetic {
namespace {

using V3 = Eigen::Vector3d;

void write(const std::filesystem::path& p, const std::string& s) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

nlohmann::json arr(const V3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

double fixture_angle(double t) { return 0.6 * std::sin(M_PI * t / 2) + 0.2 * t; }

void write_fixture(const std::filesystem::path& dir, const nlohmann::json& render_settings, double horizon_s, double step_s,
                   const std::vector<FixtureCase>& cases) {
  const double deg = M_PI / 180;
  const double rho = 19.8 * deg, theta = 35.3 * deg, eps = 6.0 * deg, tau = 8.0 * deg;
  const double th_re = std::atan(std::tan(theta) * std::cos(rho)), tau_re = std::atan(std::tan(tau) * std::cos(eps));
  const V3 si0(std::cos(rho) * std::cos(th_re), std::sin(rho) * std::cos(th_re), std::sin(th_re));
  const V3 sj(std::sin(eps) * std::cos(tau_re), std::cos(eps) * std::cos(tau_re), std::sin(tau_re));
  const V3 P(0.0544, 0, 0.1080);
  const V3 r_toes(0.2177, 0, 0.0367), r_foot(0.0907, 0, 0.0562), r_leg(0.0544, 0, 0.3513);
  nlohmann::json manifest = {{"program", {{"name", "talus"}, {"version", "test-fixture"}}}, {"render_settings", render_settings},
                             {"cases", nlohmann::json::array()}};
  for (const auto& c : cases) {
    const std::string rel = c.study + "/" + c.name;
    manifest["cases"].push_back({{"study", c.study}, {"case", c.name}, {"dir", rel}, {"status", "ok"}});
    const V3 Pi0 = P - V3(0, 0, c.link_length);
    nlohmann::json model = {
        {"name", "fixture"},
        {"gravity_m_s2", {0, 0, -9.81}},
        {"bodies",
         {{{"name", "toes"}, {"mass_kg", 0.2051}, {"inertia_kg_m2", {0.0001003, 0.0001003, 0.0002006}}, {"position_m", arr(r_toes)},
           {"euler_parameters", {1, 0, 0, 0}}, {"length_m", 0.0797}},
          {{"name", "main_foot"}, {"mass_kg", 1.2}, {"inertia_kg_m2", {0.0013818, 0.0038337, 0.0037110}}, {"position_m", arr(r_foot)},
           {"euler_parameters", {1, 0, 0, 0}}, {"length_m", 0.1903}},
          {{"name", "leg"}, {"mass_kg", 3.51}, {"inertia_kg_m2", {0.0477209, 0.0483791, 0.0048}}, {"position_m", arr(r_leg)},
           {"euler_parameters", {1, 0, 0, 0}}, {"length_m", 0.43}}}},
        {"joints",
         {{{"name", "mtp"}, {"type", "revolute"}, {"body_i", "toes"}, {"body_j", "main_foot"}, {"point_m", {0.1831, 0, 0.0307}},
           {"axis_m", {0, 1, 0}}},
          {{"name", "ankle"}, {"type", c.link_length > 0 ? "modified_universal" : "universal"}, {"body_i", "main_foot"},
           {"body_j", "leg"}, {"point_j_m", arr(P)}, {"point_i_m", arr(Pi0)}, {"axis_i", arr(si0)}, {"axis_j", arr(sj)},
           {"link_length_m", c.link_length}}}},
        {"observe", "main_foot"}};
    write(dir / rel / "model.json", model.dump(2));
    std::string poses = "t";
    for (const char* b : {"toes", "main_foot", "leg"})
      for (const char* k : {".x", ".y", ".z", ".e0", ".e1", ".e2", ".e3"}) poses += std::string(",") + b + k;
    for (const char* k : {"Pj", "Pi", "sj", "si"})
      for (const char* a : {".x", ".y", ".z"}) poses += std::string(",ankle.") + k + a;
    poses += "\n";
    std::string ts = "t,x,y,z,latitude_deg,longitude_deg\n";
    const int n = static_cast<int>(std::lround(horizon_s / step_s));
    char buf[64];
    auto put = [&](std::string& s, double v) {
      std::snprintf(buf, sizeof buf, ",%.12e", v);
      s += buf;
    };
    for (int k = 0; k <= n; ++k) {
      const double t = k * step_s;
      const double a = fixture_angle(t);
      const Eigen::AngleAxisd R(a, sj);
      const Eigen::Matrix3d A = R.toRotationMatrix();
      const Eigen::Vector4d e(std::cos(a / 2), sj.x() * std::sin(a / 2), sj.y() * std::sin(a / 2), sj.z() * std::sin(a / 2));
      std::snprintf(buf, sizeof buf, "%.12e", t);
      poses += buf;
      for (const V3& r0 : {r_toes, r_foot}) {
        const V3 r = P + A * (r0 - P);
        for (int i = 0; i < 3; ++i) put(poses, r[i]);
        for (int i = 0; i < 4; ++i) put(poses, e[i]);
      }
      for (int i = 0; i < 3; ++i) put(poses, r_leg[i]);
      for (double v : {1.0, 0.0, 0.0, 0.0}) put(poses, v);
      const V3 Pi = P + A * (Pi0 - P), si = A * si0;
      for (const V3& v : {P, Pi, sj, si})
        for (int i = 0; i < 3; ++i) put(poses, v[i]);
      poses += "\n";
      const V3 rf = P + A * (r_foot - P);
      std::snprintf(buf, sizeof buf, "%.12e", t);
      ts += buf;
      for (int i = 0; i < 3; ++i) put(ts, rf[i]);
      put(ts, a / deg);
      put(ts, 0.0);
      ts += "\n";
    }
    write(dir / rel / "poses.csv", poses);
    write(dir / rel / "timeseries.csv", ts);
  }
  write(dir / "manifest.json", manifest.dump(2));
}

}  // namespace talus::render::synthetic
