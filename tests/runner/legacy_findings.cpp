#include "tests/runner/legacy_findings.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "io/io.h"
#include "io/run_folder.h"

namespace talus::testing::legacy {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

struct Series {
  std::vector<double> t, x, y, z, vy, ay, energy, lat, lon, m_mr;
};

std::optional<Series> load(const fs::path& run, const std::string& study, const std::string& id) {
  const fs::path p = run / study / id / "timeseries.csv";
  if (!fs::exists(p)) return std::nullopt;
  const io::Table t = io::read_csv(p);
  Series s;
  s.t = t.series("t"); s.x = t.series("x"); s.y = t.series("y"); s.z = t.series("z");
  s.vy = t.series("vy"); s.ay = t.series("ay"); s.energy = t.series("energy");
  // the cone's outputs are <element>.<output>: the element that reports a latitude
  std::string cone;
  for (const auto& c : t.columns)
    if (c.size() > 13 && c.compare(c.size() - 13, 13, ".latitude_deg") == 0) { cone = c.substr(0, c.size() - 13); break; }
  if (cone.empty()) {  // a run written before the element columns
    s.lat = t.series("latitude_deg"); s.lon = t.series("longitude_deg"); s.m_mr = t.series("m_mr");
  } else {
    s.lat = t.series(cone + ".latitude_deg"); s.lon = t.series(cone + ".longitude_deg"); s.m_mr = t.series(cone + ".moment_N_m");
  }
  return s;
}

double amplitude(const std::vector<double>& v) {
  auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}
double mean_offset(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x - v.front();
  return s / static_cast<double>(v.size());
}
double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) { ma += a[i]; mb += b[i]; }
  ma /= static_cast<double>(n); mb /= static_cast<double>(n);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb); saa += (a[i] - ma) * (a[i] - ma); sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(std::max(saa * sbb, 1e-300));
}
// first time the latitude reaches `deg` in the plantarflexion sector (longitude within 45° of 0)
std::optional<double> first_plantarflexion(const Series& s, double deg) {
  for (size_t i = 0; i < s.t.size(); ++i)
    if (s.lat[i] >= deg && (s.lon[i] <= 45.0 || s.lon[i] >= 315.0)) return s.t[i];
  return std::nullopt;
}
double max_plantarflexion(const Series& s) {
  double m = 0.0;
  for (size_t i = 0; i < s.t.size(); ++i)
    if (s.lon[i] <= 45.0 || s.lon[i] >= 315.0) m = std::max(m, s.lat[i]);
  return m;
}
double value_at(const Series& s, const std::vector<double>& v, double t) {
  auto it = std::lower_bound(s.t.begin(), s.t.end(), t - 1e-12);
  return v[static_cast<size_t>(std::min<long>(it - s.t.begin(), static_cast<long>(v.size()) - 1))];
}

json finding(int id, const std::string& statement, std::optional<bool> verdict, json numbers, const std::string& detail) {
  return {{"id", id}, {"statement", statement},
          {"verdict", !verdict ? "not evaluated" : *verdict ? "confirmed" : "not confirmed"},
          {"numbers", std::move(numbers)}, {"detail", detail}};
}

}  // namespace

json evaluate_findings(const fs::path& run) {
  json out = json::array();
  const auto fc = load(run, "free-motion", "classical"), fm = load(run, "free-motion", "modified");
  const std::string missing = "the cases it needs are not in this run";

  // 1. sagittal alike, transverse and frontal not
  if (fc && fm) {
    const size_t n = std::min(fc->t.size(), fm->t.size());
    double d_sag = 0, d_ml = 0;
    for (size_t i = 0; i < n; ++i) {
      d_sag = std::max(d_sag, std::hypot(fc->x[i] - fm->x[i], fc->z[i] - fm->z[i]));
      d_ml = std::max(d_ml, std::abs(fc->y[i] - fm->y[i]));
    }
    const double range_sag = std::max({amplitude(fc->x), amplitude(fc->z), amplitude(fm->x), amplitude(fm->z)});
    const double range_ml = std::max(amplitude(fc->y), amplitude(fm->y));
    const double rel_sag = d_sag / range_sag, rel_ml = d_ml / std::max(range_ml, 1e-300);
    out.push_back(finding(1, "Sagittal trajectories of the two models hardly differ; transverse and frontal ones do.",
                          rel_sag < 0.25 && rel_ml > 2.0 * rel_sag,
                          {{"max_sagittal_difference_m", d_sag}, {"sagittal_range_m", range_sag},
                           {"relative_sagittal_difference", rel_sag}, {"max_mediolateral_difference_m", d_ml},
                           {"mediolateral_range_m", range_ml}, {"relative_mediolateral_difference", rel_ml}},
                          "confirmed when the largest sagittal (x-z) distance between the two trajectories is under 25 % "
                          "of the sagittal range and the relative mediolateral difference is more than twice it"));
  } else out.push_back(finding(1, "Sagittal trajectories of the two models hardly differ; transverse and frontal ones do.", std::nullopt, json::object(), missing));

  // 2, 3, 4: mediolateral amplitude, drift, velocity and acceleration
  if (fc && fm) {
    const double ac = amplitude(fc->y), am = amplitude(fm->y);
    out.push_back(finding(2, "Mediolateral amplitude is larger with the modified joint.", am > ac,
                          {{"amplitude_y_classical_m", ac}, {"amplitude_y_modified_m", am}, {"ratio", am / ac}},
                          "amplitude = max(y) - min(y) of the main foot's centre of mass over the horizon"));
    const double mc = mean_offset(fc->y), mm = mean_offset(fm->y);
    out.push_back(finding(3, "The foot drifts laterally (-y) with the classical joint and medially (+y) with the modified.",
                          mc < 0.0 && mm > 0.0,
                          {{"mean_y_offset_classical_m", mc}, {"mean_y_offset_modified_m", mm}},
                          "mean of y(t) - y(0) over the horizon; +y is medial for this right foot"));
    const double vc = max_abs(fc->vy), vm = max_abs(fm->vy), acc_c = max_abs(fc->ay), acc_m = max_abs(fm->ay);
    const double rv = correlation(fc->vy, fm->vy), ra = correlation(fc->ay, fm->ay);
    out.push_back(finding(4, "Mediolateral velocity and acceleration are larger with the modified joint and of opposite sign.",
                          vm > vc && acc_m > acc_c && rv < 0.0 && ra < 0.0,
                          {{"max_abs_vy_classical_m_s", vc}, {"max_abs_vy_modified_m_s", vm},
                           {"max_abs_ay_classical_m_s2", acc_c}, {"max_abs_ay_modified_m_s2", acc_m},
                           {"correlation_vy", rv}, {"correlation_ay", ra}},
                          "opposite sign = negative correlation of the two models' series"));
  } else {
    for (int id : {2, 3, 4}) out.push_back(finding(id, id == 2 ? "Mediolateral amplitude is larger with the modified joint." : id == 3 ? "The foot drifts laterally (-y) with the classical joint and medially (+y) with the modified." : "Mediolateral velocity and acceleration are larger with the modified joint and of opposite sign.", std::nullopt, json::object(), missing));
  }

  // 5. plantarflexion beyond 35° without the cone
  if (fc && fm) {
    const double pc = max_plantarflexion(*fc), pm = max_plantarflexion(*fm);
    out.push_back(finding(5, "Without range-of-motion restriction, plantarflexion exceeds 35 deg in both models.",
                          pc > 35.0 && pm > 35.0, {{"max_plantarflexion_classical_deg", pc}, {"max_plantarflexion_modified_deg", pm}},
                          "largest latitude with the longitude within 45 deg of the plantarflexion direction (0 deg)"));
  } else out.push_back(finding(5, "Without range-of-motion restriction, plantarflexion exceeds 35 deg in both models.", std::nullopt, json::object(), missing));

  // 6. energy dips and recovers without dissipation; falls to a plateau with it
  {
    const auto rc = load(run, "range-of-motion", "classical"), rm = load(run, "range-of-motion", "modified");
    const auto dc = load(run, "range-of-motion", "classical-damped"), dm = load(run, "range-of-motion", "modified-damped");
    if (rc && rm && dc && dm) {
      json nums = json::object();
      bool ok = true;
      for (const auto& [name, s] : {std::pair{"classical", &*rc}, std::pair{"modified", &*rm}}) {
        const double e0 = s->energy.front();
        double dip = 0.0, off_contact = 0.0;
        int contacts = 0;
        bool in = false;
        for (size_t i = 0; i < s->t.size(); ++i) {
          const bool c = s->m_mr[i] > 0.0;
          if (c && !in) ++contacts;
          in = c;
          if (c) dip = std::max(dip, e0 - s->energy[i]);
          else off_contact = std::max(off_contact, std::abs(s->energy[i] - e0));
        }
        nums[std::string(name) + "_contacts"] = contacts;
        nums[std::string(name) + "_max_dip_J"] = dip;
        nums[std::string(name) + "_max_deviation_off_contact_J"] = off_contact;
        ok = ok && contacts > 0 && dip > 100.0 * off_contact;
      }
      for (const auto& [name, s] : {std::pair{"classical_damped", &*dc}, std::pair{"modified_damped", &*dm}}) {
        const double e0 = s->energy.front(), e_end = s->energy.back();
        const double e_before = value_at(*s, s->energy, s->t.back() - 1.0);
        nums[std::string(name) + "_energy_lost_J"] = e0 - e_end;
        nums[std::string(name) + "_change_in_last_second_J"] = e_before - e_end;
        ok = ok && e0 - e_end > 0.0 && std::abs(e_before - e_end) < 0.01 * (e0 - e_end);
      }
      out.push_back(finding(6, "Without dissipation, mechanical energy dips at each limit contact and recovers; with dissipation it falls to a plateau.",
                            ok, nums, "recovers: off-contact deviation from E(0) under 1 % of the deepest dip; plateau: "
                                      "change over the last second under 1 % of the energy lost"));
    } else out.push_back(finding(6, "Without dissipation, mechanical energy dips at each limit contact and recovers; with dissipation it falls to a plateau.", std::nullopt, json::object(), missing));

    // 7. time to the plantarflexion limit with dissipation
    if (dc && dm) {
      const auto tc = first_plantarflexion(*dc, 35.0), tm = first_plantarflexion(*dm, 35.0);
      // for comparison with the paper's reading of Fig. 17: when the mechanical energy reaches its
      // plateau (within 1 % of the energy finally lost)
      auto plateau = [](const Series& s) {
        const double e0 = s.energy.front(), e_end = s.energy.back();
        for (size_t i = 0; i < s.t.size(); ++i)
          if (s.energy[i] - e_end <= 0.01 * (e0 - e_end)) return s.t[i];
        return s.t.back();
      };
      json nums = {{"first_35deg_classical_s", tc ? json(*tc) : json(nullptr)},
                   {"first_35deg_modified_s", tm ? json(*tm) : json(nullptr)},
                   {"paper_classical_s", 0.73}, {"paper_modified_s", 0.43},
                   {"energy_plateau_classical_s", plateau(*dc)}, {"energy_plateau_modified_s", plateau(*dm)},
                   {"modified_reaches_limit_first", tc && tm && *tm < *tc}};
      const bool ok = tc && tm && std::abs(*tc - 0.73) <= 0.1 && std::abs(*tm - 0.43) <= 0.1;
      out.push_back(finding(7, "With dissipation the plantarflexion limit is reached at about 0.73 s (classical) and 0.43 s (modified).",
                            ok, nums, "first instant the latitude reaches 35 deg in the plantarflexion sector; "
                                      "confirmed within 0.1 s of the paper's times"));
    } else out.push_back(finding(7, "With dissipation the plantarflexion limit is reached at about 0.73 s (classical) and 0.43 s (modified).", std::nullopt, json::object(), missing));
  }

  // 8. cost for 1 s
  {
    std::optional<double> nfe[3][2];  // free, rom, rom-damped x classical, modified
    if (fs::exists(run / "cost.csv")) {
      for (const io::run_folder::CostRow& r : io::run_folder::read_cost_csv(run / "cost.csv")) {
        if (r.horizon_s != 1.0 || r.status != "ok") continue;
        const int row = r.study == "free-motion" ? 0 : r.id.find("damped") != std::string::npos ? 2 : 1;
        if (r.study != "free-motion" && r.study != "range-of-motion") continue;
        const int col = r.id.rfind("classical", 0) == 0 ? 0 : r.id.rfind("modified", 0) == 0 ? 1 : -1;
        if (col >= 0) nfe[row][col] = r.counters.at("nfe") + r.counters.at("nfe_ls");
      }
    }
    if (nfe[0][0] && nfe[0][1] && nfe[1][0] && nfe[1][1]) {
      const double r_free = *nfe[0][1] / *nfe[0][0], r_rom = *nfe[1][1] / *nfe[1][0];
      json nums = {{"nfe_free_classical", *nfe[0][0]}, {"nfe_free_modified", *nfe[0][1]},
                   {"nfe_rom_classical", *nfe[1][0]}, {"nfe_rom_modified", *nfe[1][1]},
                   {"ratio_free", r_free}, {"ratio_rom", r_rom}};
      if (nfe[2][0] && nfe[2][1]) {
        nums["nfe_rom_damped_classical"] = *nfe[2][0];
        nums["nfe_rom_damped_modified"] = *nfe[2][1];
        nums["ratio_rom_damped"] = *nfe[2][1] / *nfe[2][0];
      }
      out.push_back(finding(8, "The modified joint costs slightly more function evaluations without ROM, clearly more with ROM.",
                            r_free > 1.0 && r_rom > r_free && r_rom > 1.1, nums,
                            "function evaluations = nfe + nfe_ls for 1 s (cost.csv); confirmed when the free-motion ratio "
                            "modified/classical exceeds 1 and the ROM ratio exceeds both it and 1.1"));
    } else out.push_back(finding(8, "The modified joint costs slightly more function evaluations without ROM, clearly more with ROM.", std::nullopt, json::object(), "the 1-s cost runs are not in this run"));
  }

  // 9. link length
  {
    const char* ids[4] = {"l0.0000", "l0.0360", "l0.0417", "l0.0474"};
    std::vector<Series> s;
    for (const char* id : ids)
      if (auto x = load(run, "link-length", id)) s.push_back(std::move(*x));
    if (s.size() == 4) {
      json nums = json::object();
      bool medial = true, grows = true;
      for (size_t k = 0; k < 4; ++k) {
        nums[std::string("mean_y_offset_") + ids[k] + "_m"] = mean_offset(s[k].y);
        nums[std::string("amplitude_y_") + ids[k] + "_m"] = amplitude(s[k].y);
        if (k) {
          medial = medial && mean_offset(s[k].y) > mean_offset(s[k - 1].y);
          grows = grows && amplitude(s[k].y) > amplitude(s[k - 1].y);
        }
      }
      nums["progressively_medial"] = medial;
      nums["amplitude_grows"] = grows;
      out.push_back(finding(9, "As l grows, the foot centre of mass moves progressively medially and its amplitude grows.",
                            medial && grows, nums, "mean y offset and mediolateral amplitude strictly increasing with l"));
    } else out.push_back(finding(9, "As l grows, the foot centre of mass moves progressively medially and its amplitude grows.", std::nullopt, json::object(), missing));
  }
  return {{"findings", out}};
}

}  // namespace talus::testing::legacy
