// The quantity table (see quantities.h).
#include "io/quantities.h"

#include <algorithm>

namespace talus::io {

const std::vector<QuantityRule>& quantity_rules() {
  // full names first, then unit suffixes, longest first (so "_m_s2" wins over "_m_s" and "_s2")
  static const std::vector<QuantityRule> rules = {
      {"t", "s", "time [s]", "time"},
      {"time", "s", "time [s]", "time"},  // the time column of OpenSim storage files
      // a model's axis_names add what the axes mean ("x, anteroposterior [m]"; reports/figures.cpp)
      {"x", "m", "x [m]", "length"},
      {"y", "m", "y [m]", "length"},
      {"z", "m", "z [m]", "length"},
      {"vx", "m/s", "vx [m/s]", "velocity"},
      {"vy", "m/s", "vy [m/s]", "velocity"},
      {"vz", "m/s", "vz [m/s]", "velocity"},
      {"ax", "m/s\u00b2", "ax [m/s\u00b2]", "acceleration"},
      {"ay", "m/s\u00b2", "ay [m/s\u00b2]", "acceleration"},
      {"az", "m/s\u00b2", "az [m/s\u00b2]", "acceleration"},
      {"energy", "J", "mechanical energy [J]", "energy"},
      {"kinetic", "J", "kinetic energy [J]", "energy"},
      {"potential", "J", "potential energy [J]", "energy"},
      {"stored", "J", "stored energy [J]", "energy"},
      {"energy_balance", "J", "energy balance residual [J]", "energy"},
      {"constraint_norm", "", "\u2016\u03a6\u2016 (2-norm)", ""},
      {"nfe + nfe_ls", "", "RHS evaluations (nfe + nfe_ls)", ""},
      {"euler_norm_dev", "", "max |\u2016p\u2016 \u2212 1| over bodies", ""},
      // the element outputs of today's files (before "<element>.<output>" names)
      {"damper_work", "J", "damper work [J]", "energy"},
      {"m_mr", "N\u00b7m", "cone moment [N\u00b7m]", "moment"},
      {"m_d", "N\u00b7m", "damper moment [N\u00b7m]", "moment"},
      {"latitude_deg", "deg", "latitude \u03c3 [\u00b0]", "angle"},
      {"longitude_deg", "deg", "longitude \u03c8 [\u00b0]", "angle"},
      {"sigma_max_deg", "deg", "limit \u03c3_max [\u00b0]", "angle"},
      {"kappa_deg", "deg", "excess \u03ba [\u00b0]", "angle"},
      // unit suffixes
      {"*_m_s2", "m/s\u00b2", "", "acceleration"},
      {"*_rad_s", "rad/s", "", "angular velocity"},
      {"*_deg_s", "deg/s", "", "angular velocity"},
      {"*_N_m_s", "N\u00b7m\u00b7s", "", "rotational damping"},
      {"*_N_m", "N\u00b7m", "", "moment"},
      {"*_m_s", "m/s", "", "velocity"},
      {"*_deg", "deg", "", "angle"},
      {"*_rad", "rad", "", "angle"},
      {"*_kg", "kg", "", "mass"},
      {"*_J", "J", "", "energy"},
      {"*_W", "W", "", "power"},
      {"*_N", "N", "", "force"},
      {"*_m", "m", "", "length"},
      {"*_s", "s", "", "time"},
  };
  return rules;
}

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// what the unit shows as on an axis
std::string shown_unit(const std::string& u) { return u == "deg" ? "\u00b0" : u; }

}  // namespace

Quantity quantity(const std::string& column) {
  Quantity q;
  q.column = column;
  const auto dot = column.rfind('.');
  const std::string output = dot == std::string::npos ? column : column.substr(dot + 1);
  for (const QuantityRule& r : quantity_rules()) {
    if (r.match[0] == '*') continue;
    if (r.match == column || r.match == output) {
      q.unit = r.unit;
      q.kind = r.kind;
      // an element's output keeps the element's name in its label
      q.label = r.match == column ? r.label : column + (r.unit.empty() ? "" : " [" + shown_unit(r.unit) + "]");
      return q;
    }
  }
  for (const QuantityRule& r : quantity_rules()) {
    if (r.match[0] != '*' || !ends_with(output, r.match.substr(1))) continue;
    q.unit = r.unit;
    q.kind = r.kind;
    q.label = column + " [" + shown_unit(r.unit) + "]";
    return q;
  }
  q.label = column;
  return q;
}

std::string short_name(const Quantity& q) { return q.unit.empty() ? q.column : q.column + " [" + q.unit + "]"; }

Axis axis_of(const std::vector<std::string>& columns) {
  std::vector<std::string> uniq;
  for (const std::string& c : columns)
    if (std::find(uniq.begin(), uniq.end(), c) == uniq.end()) uniq.push_back(c);
  if (uniq.empty()) return {"", ""};
  if (uniq.size() == 1) {
    const Quantity q = quantity(uniq[0]);
    return {q.label, short_name(q)};
  }
  const Quantity first = quantity(uniq[0]);
  bool same = !first.unit.empty() && !first.kind.empty();
  for (const std::string& c : uniq) same = same && quantity(c).unit == first.unit;
  if (same) return {first.kind + " [" + shown_unit(first.unit) + "]", first.kind + " [" + first.unit + "]"};
  std::string names;
  for (const std::string& c : uniq) names += (names.empty() ? "" : ", ") + c;
  return {names, names};
}

}  // namespace talus::io
