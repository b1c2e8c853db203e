// Synthetic run folder for the report tests (see fixture.h). The motion is made up but shaped like
// the paper's: the foot swings about the talocrural centre P, the classical joint drifts laterally
// and the modified one medially, the cone bounds plantarflexion at 35 deg, damping settles it.
#include "tests/reports/fixture.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace talus::reports::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kP[3] = {0.0544, 0.0, 0.1080};     // talocrural centre (experiments/models/foot_leg.json)
const double kRel[3] = {0.0363, 0.0, -0.0518};  // main foot's centre of mass from P at t = 0

struct CaseDef {
  std::string study, name;
  bool modified = false, rom = false, damped = false;
  double l = 0;
};

std::vector<CaseDef> cases() {
  return {{"free-motion", "classical", false, false, false, 0.0},
          {"free-motion", "modified", true, false, false, 0.0417},
          {"range-of-motion", "classical", false, true, false, 0.0},
          {"range-of-motion", "modified", true, true, false, 0.0417},
          {"range-of-motion", "classical-damped", false, true, true, 0.0},
          {"range-of-motion", "modified-damped", true, true, true, 0.0417},
          {"link-length", "l0.0000", false, false, false, 0.0},
          {"link-length", "l0.0360", true, false, false, 0.0360},
          {"link-length", "l0.0417", true, false, false, 0.0417},
          {"link-length", "l0.0474", true, false, false, 0.0474}};
}

void write(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f << s;
  if (!f) throw std::runtime_error("fixture: cannot write " + p.string());
}

// plantarflexion angle [rad] of a case at t
double theta(const CaseDef& c, double t) {
  double f = c.modified ? 0.78 : 0.80;
  if (!c.rom) return 0.5 * (c.modified ? 1.05 : 1.0) * (1 - std::cos(2 * kPi * f * t));
  if (!c.damped) return 0.66 * std::fabs(std::sin(2 * kPi * 0.6 * t));
  double tau = c.modified ? 0.2 : 0.35;
  return 0.6109 * (1 - std::exp(-t / tau) * std::cos(2 * kPi * 0.9 * t));
}

double y_of(const CaseDef& c, double t, bool flip) {
  double drift, amp;
  if (c.study == "link-length") {
    drift = -0.004 + c.l / 0.0474 * 0.012;
    amp = 0.003 + c.l * 0.06;
  } else {
    drift = c.modified ? 0.006 : -0.004;
    amp = c.modified ? -0.005 : 0.003;  // opposite phase: velocities of opposite sign
    if (flip && c.study == "free-motion") drift = -drift;
    if (c.damped) amp *= std::exp(-t);
  }
  return drift * t / 5.0 + amp * std::sin(2 * kPi * 0.8 * t);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12e", v);
  return b;
}

struct Stats {
  double max_phi = 0, energy_drift = 0;
};

Stats write_timeseries(const fs::path& file, const CaseDef& c, const FixtureOptions& opt) {
  const int n = opt.rows;
  const double dt = 5.0 / (n - 1);
  std::vector<double> t(n), x(n), y(n), z(n), th(n);
  for (int i = 0; i < n; ++i) {
    t[i] = i * dt;
    th[i] = theta(c, t[i]);
    double ct = std::cos(th[i]), st = std::sin(th[i]);
    x[i] = kP[0] + kRel[0] * ct + kRel[2] * st;
    z[i] = kP[2] - kRel[0] * st + kRel[2] * ct;
    y[i] = y_of(c, t[i], opt.flip_ml_drift);
  }
  auto d = [&](const std::vector<double>& v, int i) {
    if (i == 0) return (v[1] - v[0]) / dt;
    if (i == n - 1) return (v[n - 1] - v[n - 2]) / dt;
    return (v[i + 1] - v[i - 1]) / (2 * dt);
  };
  std::vector<double> vx(n), vy(n), vz(n), w(n);
  for (int i = 0; i < n; ++i) vx[i] = d(x, i), vy[i] = d(y, i), vz[i] = d(z, i), w[i] = d(th, i);
  std::string out =
      "t,x,y,z,vx,vy,vz,ax,ay,az,energy,ankle_rom.latitude_deg,ankle_rom.longitude_deg,constraint_norm,kinetic,"
      "potential,stored,ankle_damper.work_J,energy_balance,ankle_rom.sigma_max_deg,ankle_rom.kappa_deg,"
      "ankle_rom.moment_N_m,ankle_damper.moment_N_m,euler_norm_dev\n";
  Stats s;
  const double e0 = -0.52, e_plateau = -0.61;
  for (int i = 0; i < n; ++i) {
    double ax = d(vx, i), ay = d(vy, i), az = d(vz, i);
    double energy = e0 + 1e-7 * std::sin(t[i]);
    if (c.rom && !c.damped) {
      double phase = std::fmod(t[i] * 1.2, 1.0);  // contacts at the zeros of |sin|
      double dist = std::min(phase, 1 - phase);
      energy = e0 - 0.05 * std::exp(-dist * dist / 0.002);
    }
    if (c.damped) energy = e_plateau + (e0 - e_plateau) * std::exp(-t[i] / (c.modified ? 0.2 : 0.35));
    double kinetic = 0.6 * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    double lat = std::fabs(th[i]) * 180 / kPi, kappa = lat - 35.0;
    double phi = 1e-12 + 2e-12 * std::fabs(std::sin(3 * t[i])) * (1 + t[i]);
    double balance = 1e-10 * t[i] * std::sin(2 * t[i]);
    double m_mr = c.rom && kappa > 0 ? 226.0 * std::min(kappa / 11.5, 1.0) : 0.0;
    double m_d = c.damped ? 0.568 * std::fabs(w[i]) : 0.0;
    double vals[24] = {t[i], x[i], y[i], z[i], vx[i], vy[i], vz[i], ax, ay, az, energy, lat, 0.0, phi, kinetic,
                       energy - kinetic, c.rom ? 0.01 * std::max(kappa, 0.0) : 0.0,
                       c.damped ? energy - e0 : 0.0, balance, 35.0, kappa, m_mr, m_d, 1e-15 * t[i]};
    for (int j = 0; j < 24; ++j) {
      if (j) out += ',';
      out += fmt(vals[j]);
    }
    out += "\n";
    s.max_phi = std::max(s.max_phi, phi);
    s.energy_drift = std::max(s.energy_drift, std::fabs(balance));
  }
  write(file, out);
  return s;
}

json vec(double a, double b, double c) { return json::array({a, b, c}); }

json model_of(const CaseDef& c) {
  json bodies = json::array(
      {{{"name", "toes"}, {"mass_kg", 0.2051}, {"inertia_kg_m2", vec(0.0001003, 0.0001003, 0.0002006)},
        {"position_m", vec(0.2177, 0, 0.0367)}, {"euler_parameters", json::array({1, 0, 0, 0})}, {"length_m", 0.0797}},
       {{"name", "main_foot"}, {"mass_kg", 1.2}, {"inertia_kg_m2", vec(0.0013818, 0.0038337, 0.0037110)},
        {"position_m", vec(0.0907, 0, 0.0562)}, {"euler_parameters", json::array({1, 0, 0, 0})}, {"length_m", 0.1903}},
       {{"name", "leg"}, {"mass_kg", 3.51}, {"inertia_kg_m2", vec(0.0477209, 0.0483791, 0.0048)},
        {"position_m", vec(0.0544, 0, 0.3513)}, {"euler_parameters", json::array({1, 0, 0, 0})}, {"length_m", 0.43}}});
  json ankle = {{"name", "ankle"},
                {"type", c.l > 0 ? "modified_universal" : "universal"},
                {"body_i", "main_foot"},
                {"body_j", "leg"},
                {"point_j_m", vec(kP[0], kP[1], kP[2])},
                {"point_i_m", vec(kP[0], kP[1], kP[2] - c.l)},
                {"axis_i", vec(0.78304, 0.28191, 0.55442)},
                {"axis_j", vec(0.10352, 0.98495, 0.13843)}};
  if (c.l > 0) ankle["link_length_m"] = c.l;
  json joints = json::array({{{"name", "leg_ground"}, {"type", "ground_fixed"}, {"body_i", "leg"}},
                             {{"name", "mtp"}, {"type", "revolute"}, {"body_i", "toes"}, {"body_j", "main_foot"},
                              {"point_m", vec(0.1831, 0, 0.0307)}, {"axis", vec(0, 1, 0)}},
                             {{"name", "mtp_lock"}, {"type", "constant_angle"}, {"body_i", "toes"}, {"body_j", "main_foot"}},
                             ankle});
  json forces = json::array({{{"type", "gravity"}}});
  if (c.rom)
    forces.push_back({{"type", "rom_cone"}, {"reference", "leg"}, {"moving", "main_foot"}, {"m_p_N_m", 226.0},
                      {"delta_sigma_deg", 11.5},
                      {"knots_deg", json::array({json::array({0, 35}), json::array({90, 35}), json::array({180, 20}),
                                                 json::array({270, 25})})}});
  if (c.damped) forces.push_back({{"type", "joint_damper"}, {"j_h_N_m_s", 0.568}});
  return {{"name", "foot-and-leg, " + c.study + "/" + c.name}, {"gravity_m_s2", vec(0, 0, -9.81)},
          {"bodies", bodies}, {"joints", joints}, {"forces", forces}, {"observe", "main_foot"}};
}

json counters(const CaseDef& c, double horizon) {
  double base = (c.rom ? 5200 : 2100) * (c.modified ? (c.rom ? 1.35 : 1.06) : 1.0) * (c.damped ? 0.85 : 1.0);
  double nfe = std::round(base * (horizon >= 5 ? 3.1 : 1.0));
  return {{"nfe", nfe}, {"nfe_ls", std::round(nfe * 0.18)}, {"nsteps", std::round(nfe * 0.45)},
          {"nje", std::round(nfe * 0.01)}, {"netf", std::round(nfe * 0.02)}, {"nni", std::round(nfe * 0.8)},
          {"nncf", 0}};
}

// a small RGB picture: leg and foot as thick bars, the foot turned by `angle`
void write_png(const fs::path& file, int w, int h, double angle, const unsigned char color[3]) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      unsigned char g = static_cast<unsigned char>(236 - 40 * y / h);
      unsigned char* p = &px[static_cast<std::size_t>((y * w + x) * 3)];
      p[0] = g, p[1] = g, p[2] = static_cast<unsigned char>(g + 12 > 255 ? 255 : g + 12);
    }
  auto bar = [&](double x0, double y0, double x1, double y1, double r, const unsigned char c[3]) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double dx = x1 - x0, dy = y1 - y0, L2 = dx * dx + dy * dy;
        double u = L2 > 0 ? std::clamp(((x - x0) * dx + (y - y0) * dy) / L2, 0.0, 1.0) : 0.0;
        double ex = x - (x0 + u * dx), ey = y - (y0 + u * dy);
        if (ex * ex + ey * ey <= r * r) {
          unsigned char* p = &px[static_cast<std::size_t>((y * w + x) * 3)];
          p[0] = c[0], p[1] = c[1], p[2] = c[2];
        }
      }
  };
  const unsigned char leg[3] = {150, 130, 110};
  double ax = 0.45 * w, ay = 0.45 * h;
  bar(ax, 0.02 * h, ax, ay, 0.05 * w, leg);
  bar(ax - 0.1 * w * std::cos(angle), ay - 0.1 * w * std::sin(angle), ax + 0.4 * w * std::cos(angle),
      ay + 0.4 * w * std::sin(angle), 0.045 * w, color);
  fs::create_directories(file.parent_path());
  FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) throw std::runtime_error("fixture: cannot write " + file.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error("fixture: libpng failed on " + file.string());
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, &px[static_cast<std::size_t>(y * w * 3)]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

json findings_json(bool flip) {
  auto f = [](int id, const char* st, bool ok, json nums, const char* detail) {
    return json{{"id", id}, {"statement", st}, {"verdict", ok ? "confirmed" : "not confirmed"}, {"numbers", nums},
                {"detail", detail}};
  };
  json list = json::array();
  list.push_back(f(1, "Sagittal trajectories of the two models hardly differ; transverse and frontal ones do.", true,
                   {{"max_sagittal_difference_m", 0.0012}, {"max_mediolateral_difference_m", 0.0094}},
                   "sagittal paths within 1.2 mm; mediolateral ones up to 9.4 mm apart"));
  list.push_back(f(2, "Mediolateral amplitude is larger with the modified joint.", true,
                   {{"amplitude_classical_m", 0.0071}, {"amplitude_modified_m", 0.0146}}, "amplitude = max(y) - min(y)"));
  list.push_back(f(3, "The foot drifts laterally (-y) with the classical joint and medially (+y) with the modified.", !flip,
                   {{"mean_y_offset_classical_m", flip ? 0.0021 : -0.0021}, {"mean_y_offset_modified_m", flip ? -0.0031 : 0.0031}},
                   "mean of y(t) - y(0)"));
  list.push_back(f(4, "Mediolateral velocity and acceleration are larger with the modified joint and of opposite sign.", true,
                   {{"max_abs_vy_classical_m_s", 0.0152}, {"max_abs_vy_modified_m_s", 0.0261}, {"correlation_vy", -0.93}},
                   "peak |vy| 1.7 times larger, anti-correlated"));
  list.push_back(f(5, "Without range-of-motion restriction, plantarflexion exceeds 35 deg in both models.", true,
                   {{"max_plantarflexion_classical_deg", 57.3}, {"max_plantarflexion_modified_deg", 60.2}}, "largest latitude"));
  list.push_back(f(6, "Without dissipation, mechanical energy dips at each limit contact and recovers; with dissipation it falls to a plateau.",
                   true, {{"max_dip_J", 0.05}, {"recovery_J", 1.2e-7}, {"plateau_change_J", 3.4e-6}}, "dips recover"));
  list.push_back(f(7, "With dissipation the plantarflexion limit is reached at about 0.73 s (classical) and 0.43 s (modified).",
                   false, {{"t_limit_classical_s", 0.61}, {"t_limit_modified_s", 0.35}}, "both earlier than the paper's"));
  list.push_back(f(8, "The modified joint costs slightly more function evaluations without ROM, clearly more with ROM.", true,
                   {{"ratio_free", 1.06}, {"ratio_rom", 1.35}, {"ratio_rom_damped", 1.35}}, "nfe + nfe_ls for 1 s"));
  list.push_back(f(9, "As l grows, the foot centre of mass moves progressively medially and its amplitude grows.", true,
                   {{"mean_y_l0.0000_m", -0.002}, {"mean_y_l0.0474_m", 0.004}}, "monotone in l"));
  return {{"findings", list}};
}

}  // namespace

fs::path fixture_source_dir() { return TALUS_REPORTS_FIXTURES; }

void write_fixture(const fs::path& dir, const FixtureOptions& opt) {
  fs::create_directories(dir);
  // the paper's figures, report sections, claims and studies, as in experiments/paper.json
  json experiment = {{"name", "paper"}, {"description", "the three analyses of the paper (synthetic test fixture)"},
                     {"horizon_s", 5}, {"report_step_s", 0.001},
                     {"render", {{"cameras", json::array({"front"})}, {"video", {{"camera", "front"}, {"fps", 30}}}}}};
  {
    std::ifstream in(fixture_source_dir() / "../../../experiments/paper.json");
    const json paper = json::parse(in);
    for (const char* k : {"report", "figures", "claims", "studies"}) experiment[k] = paper[k];
  }
  write(dir / "experiment.json", experiment.dump(2) + "\n");
  json man = {{"program", {{"name", "talus"}, {"version", "0.1.0"}}},
              {"libraries", {{"sundials", "6.4.1"}, {"eigen", "3.4.0"}, {"nlohmann_json", "3.11.2"}}},
              {"experiment", {{"file", "experiments/paper.json"},
                              {"sha256", "3f1c0a9e5b7d2c4e6f8091a2b3c4d5e6f708192a3b4c5d6e7f8091a2b3c4d5e6"}}},
              {"render_settings", {{"cameras", json::array({"front"})}, {"video", {{"camera", "front"}, {"fps", 30}}}}},
              {"cases", json::array()},
              {"cost", json::array()}};
  std::string cost = "study,case,horizon_s,nfe,nfe_ls,nsteps,nje,netf,nni,nncf,wall_s,status\n";
  const unsigned char red[3] = {200, 32, 30}, blue[3] = {31, 95, 191};
  for (const CaseDef& c : cases()) {
    std::string id = c.study + "/" + c.name;
    fs::path cdir = dir / c.study / c.name;
    fs::create_directories(cdir);
    write(cdir / "model.json", model_of(c).dump(2) + "\n");
    bool failed = id == opt.failed_case;
    json e = {{"study", c.study}, {"case", c.name}, {"dir", id}, {"status", failed ? "failed" : "ok"},
              {"horizon_s", 5}, {"report_step_s", 0.001},
              {"solver", {{"rtol", 1e-10}, {"atol", 1e-10}, {"max_order", 5}, {"max_steps", 500000}}},
              {"counters", counters(c, 5)}, {"wall_s", 0.0412}};
    if (failed) {
      e["error"] = "CVODE CVode failed at t = 0.7310 s: CV_CONV_FAILURE (the corrector convergence test failed "
                   "repeatedly or with |h| = hmin)";
      std::error_code ec;
      fs::remove(cdir / "timeseries.csv", ec);
    } else {
      Stats s = write_timeseries(cdir / "timeseries.csv", c, opt);
      e["max_constraint_norm"] = s.max_phi;
      e["energy_drift"] = s.energy_drift;
      e["euler_norm_drift"] = 5e-15;
      if (opt.render) {
        const unsigned char* col = c.modified ? blue : red;
        for (double t : {0.0, 0.5, 1.0}) {
          char name[64];
          std::snprintf(name, sizeof name, "front-t%.3f.png", t);
          write_png(cdir / "frames" / name, 160, 120, theta(c, t), col);
        }
        write_png(cdir / "frames" / "front-strip.png", 480, 120, theta(c, 0.5), col);
        fs::copy_file(fixture_source_dir() / "tiny.webm", cdir / "video.webm", fs::copy_options::overwrite_existing);
      }
    }
    man["cases"].push_back(e);
    if (c.study != "link-length")
      for (double h : {1.0, 5.0}) {
        json k = counters(c, h);
        char row[256];
        std::snprintf(row, sizeof row, "%s,%s,%g,%.0f,%.0f,%.0f,%.0f,%.0f,%.0f,%.0f,%.4f,ok\n", c.study.c_str(),
                      c.name.c_str(), h, k["nfe"].get<double>(), k["nfe_ls"].get<double>(), k["nsteps"].get<double>(),
                      k["nje"].get<double>(), k["netf"].get<double>(), k["nni"].get<double>(), k["nncf"].get<double>(),
                      0.01 * h);
        cost += row;
        json ce = k;
        ce["study"] = c.study;
        ce["case"] = c.name;
        ce["horizon_s"] = h;
        man["cost"].push_back(ce);
      }
  }
  if (opt.render)
    man["render"] = {{"gl", "osmesa"}, {"gl_vendor", "Mesa"}, {"gl_renderer", "llvmpipe (LLVM 15.0.6, 256 bits)"},
                     {"gl_version", "4.5 (Compatibility Profile) Mesa 22.3.6"}};
  write(dir / "cost.csv", cost);
  if (opt.write_findings) write(dir / "findings.json", findings_json(opt.flip_ml_drift).dump(2) + "\n");
  write(dir / "manifest.json", man.dump(2) + "\n");
}

}  // namespace talus::reports::testing
