#include "runner/sweep.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <set>

#include "runner/claims.h"

namespace talus::runner::sweep {

const char* design_name(Design d) {
  switch (d) {
    case Design::grid: return "grid";
    case Design::zip: return "zip";
    case Design::one_at_a_time: return "one_at_a_time";
    case Design::latin_hypercube: return "latin_hypercube";
    case Design::random: return "random";
  }
  return "";
}

// --- distributions -----------------------------------------------------------------------------

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

// Acklam's rational approximation (relative error 1.2e-9), refined by one Halley step on erfc:
// README "Design notes" (sweeps)
double normal_quantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - lo) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double normal_mass(double mean, double sd, double lo, double hi) {
  const double za = (lo - mean) / sd, zb = (hi - mean) / sd;
  // in the upper tail the complement keeps the digits
  if (za > 0) return normal_cdf(-za) - normal_cdf(-zb);
  return normal_cdf(zb) - normal_cdf(za);
}

namespace {
// z in [a, b] at cumulative probability u of the standard normal truncated to [a, b]
double truncated_std(double u, double a, double b) {
  if (a > 0) return -truncated_std(1 - u, -b, -a);  // the upper tail, mirrored
  const double pa = normal_cdf(a), pb = normal_cdf(b);
  const double z = normal_quantile(pa + u * (pb - pa));
  return std::clamp(z, a, b);
}
}  // namespace

double quantile(const Parameter& p, double u) {
  switch (p.dist) {
    case Dist::uniform: return std::clamp(p.min + u * (p.max - p.min), p.min, p.max);
    case Dist::log_uniform:
      return std::clamp(std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min))), p.min, p.max);
    case Dist::normal:
      return std::clamp(p.mean + p.sd * truncated_std(u, (p.min - p.mean) / p.sd, (p.max - p.mean) / p.sd), p.min, p.max);
    case Dist::none: break;
  }
  return 0.0;
}

double Rng::open01() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

std::uint64_t Rng::below(std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  for (;;) {
    const std::uint64_t x = engine_();
    if (x < limit) return x % n;
  }
}

std::string case_id(size_t sample, size_t samples, const std::string& factor) {
  std::string digits = std::to_string(sample);
  const size_t width = std::max<size_t>(4, std::to_string(samples > 0 ? samples - 1 : 0).size());
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return "s" + digits + (factor.empty() ? "" : "-" + factor);
}

// --- generation --------------------------------------------------------------------------------

namespace {
// a parameter's value at probability u: its distribution, or one of its listed values
json draw(const Parameter& p, double u) {
  if (p.dist != Dist::none) return quantile(p, u);
  const size_t k = std::min(p.values.size() - 1, static_cast<size_t>(u * static_cast<double>(p.values.size())));
  return p.values[k];
}
}  // namespace

std::vector<Sample> generate(const Spec& s) {
  std::vector<Sample> out;
  const size_t np = s.parameters.size();
  switch (s.design) {
    case Design::grid: {
      // the first parameter varies slowest (nested loops in the order of the file)
      size_t total = 1;
      for (const auto& p : s.parameters) total *= p.values.size();
      for (size_t i = 0; i < total; ++i) {
        Sample smp;
        smp.values.resize(np);
        size_t rest = i;
        for (size_t k = np; k-- > 0;) {
          const size_t n = s.parameters[k].values.size();
          smp.values[k] = s.parameters[k].values[rest % n];
          rest /= n;
        }
        out.push_back(std::move(smp));
      }
      break;
    }
    case Design::zip: {
      const size_t n = np ? s.parameters[0].values.size() : 0;
      for (size_t i = 0; i < n; ++i) {
        Sample smp;
        for (const auto& p : s.parameters) smp.values.push_back(p.values[i]);
        out.push_back(std::move(smp));
      }
      break;
    }
    case Design::one_at_a_time: {
      Sample base;
      for (const auto& p : s.parameters) base.values.push_back(p.base);
      out.push_back(base);
      for (size_t k = 0; k < np; ++k)
        for (const json& v : s.parameters[k].values) {
          Sample smp = base;
          smp.values[k] = v;
          smp.varied = static_cast<int>(k);
          out.push_back(std::move(smp));
        }
      break;
    }
    case Design::latin_hypercube: {
      // per parameter in file order: a random permutation of the n strata (Fisher-Yates), then one
      // uniform position inside each stratum; sample i takes stratum perm[i]
      const size_t n = static_cast<size_t>(s.samples);
      Rng rng(s.seed);
      out.assign(n, Sample{std::vector<json>(np), -1});
      for (size_t k = 0; k < np; ++k) {
        std::vector<size_t> perm(n);
        for (size_t i = 0; i < n; ++i) perm[i] = i;
        for (size_t i = n; i-- > 1;) std::swap(perm[i], perm[rng.below(i + 1)]);
        for (size_t i = 0; i < n; ++i) {
          const double u = (static_cast<double>(perm[i]) + rng.open01()) / static_cast<double>(n);
          out[i].values[k] = draw(s.parameters[k], u);
        }
      }
      break;
    }
    case Design::random: {
      // sample by sample, parameter by parameter
      Rng rng(s.seed);
      for (long i = 0; i < s.samples; ++i) {
        Sample smp;
        for (const auto& p : s.parameters) smp.values.push_back(draw(p, rng.open01()));
        out.push_back(std::move(smp));
      }
      break;
    }
  }
  return out;
}

// --- evaluation --------------------------------------------------------------------------------

namespace {
class TablesData : public claims::Data {
 public:
  explicit TablesData(const std::map<std::string, const io::Table*>& t) : t_(t) {}
  const io::Table* series(const std::string& id) override {
    auto it = t_.find(id);
    return it == t_.end() ? nullptr : it->second;
  }
  const std::vector<claims::CostRow>* cost() override { return nullptr; }

 private:
  const std::map<std::string, const io::Table*>& t_;
};
std::string id_text(const json& id) { return id.is_string() ? id.get<std::string>() : id.dump(); }
}  // namespace

json case_metrics(const Spec& spec, const io::Table& series) {
  const std::map<std::string, const io::Table*> tables = {{"", &series}};
  TablesData data(tables);
  claims::Evaluator ev(data, spec.metrics);
  json out = json::object();
  for (auto it = spec.metrics.begin(); it != spec.metrics.end(); ++it) {
    try {
      out[it.key()] = ev.named(it.key());
    } catch (const claims::Absent&) {
      out[it.key()] = nullptr;
    }
  }
  return out;
}

json sample_claims(const Spec& spec, const std::map<std::string, const io::Table*>& series) {
  TablesData data(series);
  const json f = claims::evaluate(spec.claims, data);
  json out = json::object();
  for (const json& c : f["findings"]) {
    const std::string v = c["verdict"].get<std::string>();
    out[id_text(c["id"])] = v == "confirmed" ? json(true) : v == "not confirmed" ? json(false) : json();
  }
  return out;
}

json columns_json(const Spec& spec) {
  json params = json::array(), metrics = json::array(), cl = json::array(), factors = json::array();
  for (const auto& p : spec.parameters) params.push_back(p.name);
  for (auto it = spec.metrics.begin(); it != spec.metrics.end(); ++it) metrics.push_back(it.key());
  for (const auto& c : spec.claims) cl.push_back(id_text(c["id"]));
  for (const auto& f : spec.factors) factors.push_back(f.id);
  json out = {{"design", design_name(spec.design)}, {"parameters", params}, {"metrics", metrics}, {"claims", cl},
              {"factors", factors}, {"seed", spec.seed}, {"samples", spec.samples}};
  // the parameters drawn log-uniformly: the report scatters them on a logarithmic axis
  json logs = json::array();
  for (const auto& p : spec.parameters)
    if (p.dist == Dist::log_uniform) logs.push_back(p.name);
  if (!logs.empty()) out["log_parameters"] = logs;
  return out;
}

// --- parsing -----------------------------------------------------------------------------------

namespace {

// the value rounded to 15 significant digits: a range's 18 × 0.002 is the decimal 0.036
double decimal15(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return std::strtod(buf, nullptr);
}

bool column_name_ok(const std::string& s) {
  if (s.empty() || s.size() > 100) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return false;
  return true;
}

const std::set<std::string> kFixedColumns = {"study", "case", "sample", "factor", "status", "nfe", "nfe_ls", "nsteps",
                                             "nje", "netf", "nni", "nncf", "wall_s"};

// adds "case": "" where a metric of the registry takes a case and none is given
json with_implied_case(const json& v) {
  if (v.is_array()) {
    json out = json::array();
    for (const auto& x : v) out.push_back(with_implied_case(x));
    return out;
  }
  if (!v.is_object()) return v;
  json out = json::object();
  for (auto it = v.begin(); it != v.end(); ++it) out[it.key()] = with_implied_case(it.value());
  if (v.contains("metric") && v["metric"].is_string() && !v.contains("case"))
    for (const auto& e : claims::metrics())
      if (e.name == v["metric"].get<std::string>() &&
          std::find(e.keys.begin(), e.keys.end(), "case") != e.keys.end())
        out["case"] = "";
  return out;
}

// every "case" and "cases" value names a factor (or "" for the case itself where allowed)
void check_cases(const json& v, const Pointer& p, const std::set<std::string>& allowed, const std::string& what,
                 std::vector<std::pair<Pointer, std::string>>& out) {
  if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) check_cases(v[i], p / i, allowed, what, out);
    return;
  }
  if (!v.is_object()) return;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (it.key() == "case" && it.value().is_string() && !allowed.count(it.value().get<std::string>()))
      out.push_back({p / "case", "expected " + what + ", got \"" + it.value().get<std::string>() + "\""});
    else if (it.key() == "cases" && it.value().is_array())
      for (size_t i = 0; i < it.value().size(); ++i) {
        const json& c = it.value()[i];
        if (c.is_string() && !allowed.count(c.get<std::string>()))
          out.push_back({p / "cases" / i, "expected " + what + ", got \"" + c.get<std::string>() + "\""});
      }
    else check_cases(it.value(), p / it.key(), allowed, what, out);
  }
}

}  // namespace

std::optional<Spec> parse(const io::JsonDoc& doc, const json& value, const Pointer& ptr, Errors& errors,
                          const std::function<std::optional<json>(const std::string&, std::string&)>& model_value) {
  const size_t errors_before = errors.size();
  Spec s;
  ObjectReader r(doc, value, ptr, errors,
                 {"design", "parameters", "factors", "samples", "seed", "metrics", "claims", "keep_series", "render"});
  if (!r.ok()) return std::nullopt;
  const std::string design = r.string("design").value_or("");
  static const std::vector<std::pair<std::string, Design>> designs = {
      {"grid", Design::grid}, {"zip", Design::zip}, {"one_at_a_time", Design::one_at_a_time},
      {"latin_hypercube", Design::latin_hypercube}, {"random", Design::random}};
  bool design_ok = false;
  for (const auto& [n, d] : designs)
    if (n == design) { s.design = d; design_ok = true; }
  if (r.has("design") && r.get("design")->is_string() && !design_ok)
    r.error("design", "one of grid, zip, one_at_a_time, latin_hypercube, random", r.get("design"));
  const bool sampled = s.design == Design::latin_hypercube || s.design == Design::random;
  if (sampled) {
    if (auto n = r.integer("samples", true, 1, 1000000)) s.samples = *n;
    if (auto seed = r.integer("seed", false, 0, 9007199254740991L)) s.seed = static_cast<std::uint64_t>(*seed);
  } else if (design_ok) {
    for (const char* k : {"samples", "seed"})
      if (r.has(k)) r.error(k, std::string("no \"") + k + "\" (a " + design + " design takes every value it lists)", r.get(k));
  }

  std::set<std::string> names;
  if (const json* ps = r.array("parameters")) {
    if (ps->empty()) r.error("parameters", "at least one parameter", ps);
    for (size_t i = 0; i < ps->size(); ++i) {
      const Pointer pp = r.path("parameters") / i;
      ObjectReader pr(doc, (*ps)[i], pp, errors, {"name", "path", "values", "range", "distribution", "base"});
      if (!pr.ok()) continue;
      Parameter p;
      p.where = doc.where(pp);
      p.name = pr.string("name").value_or("");
      if (pr.has("name") && pr.get("name")->is_string()) {
        if (!column_name_ok(p.name)) pr.error("name", "a column name of letters, digits, '_', '.' and '-'", pr.get("name"));
        else if (kFixedColumns.count(p.name) || !names.insert(p.name).second)
          pr.error("name", "a name not used before (nor one of sweep.csv's own columns)", pr.get("name"));
      }
      p.path = pr.string("path").value_or("");
      std::optional<json> current;
      if (!p.path.empty()) {
        std::string why;
        current = model_value(p.path, why);
        if (!current) pr.error("path", "an override path into the model (" + why + ")", pr.get("path"));
      }
      const int given = pr.has("values") + pr.has("range") + pr.has("distribution");
      if (given != 1) {
        errors.add(doc.where(pp) + ": expected exactly one of \"values\", \"range\" or \"distribution\", got " + std::to_string(given));
        continue;
      }
      if (const json* v = pr.get("values")) {
        if (!v->is_array() || v->empty()) pr.error("values", "a non-empty list of values", v);
        else p.values.assign(v->begin(), v->end());
      }
      if (pr.has("range")) {
        if (const json* rv = pr.object("range")) {
          ObjectReader rr(doc, *rv, pr.path("range"), errors, {"from", "to", "count", "step"});
          const auto from = rr.number("from", true, -1e300, 1e300), to = rr.number("to", true, -1e300, 1e300);
          if (rr.has("count") == rr.has("step"))
            errors.add(doc.where(pr.path("range")) + ": expected exactly one of \"count\" or \"step\"");
          else if (from && to) {
            long count = 0;
            double step = 0.0;
            if (rr.has("count")) {
              if (auto c = rr.integer("count", true, 1, 1000000)) {
                count = *c;
                step = count > 1 ? (*to - *from) / static_cast<double>(count - 1) : 0.0;
                if (count == 1 && *to != *from) rr.error("count", "at least 2 values for a range from \"from\" to a different \"to\"", rr.get("count"));
              }
            } else if (auto st = rr.number("step", true, -1e300, 1e300)) {
              step = *st;
              const double span = (*to - *from) / step;
              if (step == 0.0 || !(span >= -1e-9)) rr.error("step", "a non-zero step leading from \"from\" towards \"to\"", rr.get("step"));
              else if (span > 1e6) rr.error("step", "at most 1000000 values", rr.get("step"));
              else count = static_cast<long>(std::floor(span + 1e-9)) + 1;
            }
            for (long k = 0; k < count; ++k)
              p.values.push_back(k == count - 1 && rr.has("count") ? *to : decimal15(*from + static_cast<double>(k) * step));
          }
        }
      }
      if (pr.has("distribution")) {
        if (const json* dv = pr.object("distribution")) {
          ObjectReader dr(doc, *dv, pr.path("distribution"), errors, {"type", "min", "max", "mean", "sd"});
          const std::string type = dr.string("type").value_or("");
          const auto lo = dr.number("min", true, -1e300, 1e300), hi = dr.number("max", true, -1e300, 1e300);
          if (type == "uniform" || type == "log_uniform") {
            p.dist = type == "uniform" ? Dist::uniform : Dist::log_uniform;
            for (const char* k : {"mean", "sd"})
              if (dr.has(k)) dr.error(k, std::string("no \"") + k + "\" for a " + type + " distribution (only min and max)", dr.get(k));
            if (type == "log_uniform" && lo && !(*lo > 0.0)) dr.error("min", "a positive lower bound (log-uniform)", dr.get("min"));
          } else if (type == "normal") {
            p.dist = Dist::normal;
            if (auto m = dr.number("mean", true, -1e300, 1e300)) p.mean = *m;
            if (auto sd = dr.number("sd", true, 0.0, 1e300, true)) p.sd = *sd;
          } else if (dr.has("type") && dr.get("type")->is_string()) {
            dr.error("type", "one of uniform, normal, log_uniform", dr.get("type"));
          }
          if (lo && hi) {
            p.min = *lo;
            p.max = *hi;
            if (!(*hi > *lo)) dr.error("max", "a bound above \"min\" (" + json(*lo).dump() + ")", dr.get("max"));
            else if (p.dist == Dist::normal && p.sd > 0.0 && normal_mass(p.mean, p.sd, p.min, p.max) < 1e-9)
              errors.add(doc.where(pr.path("distribution")) + ": expected a truncation window where the normal has mass, got " +
                         json(normal_mass(p.mean, p.sd, p.min, p.max)).dump() + " of its probability between min and max");
          }
        }
      }
      if (design_ok) {
        if (sampled && pr.has("range"))
          pr.error("range", "a \"distribution\" or a list of \"values\" (a " + design + " design draws; a range is for grid, zip and one_at_a_time)", pr.get("range"));
        if (!sampled && pr.has("distribution"))
          pr.error("distribution", "\"values\" or a \"range\" (a " + design + " design takes listed values; distributions are for latin_hypercube and random)", pr.get("distribution"));
      }
      if (s.design == Design::one_at_a_time && design_ok) {
        if (const json* b = pr.get("base")) p.base = *b;
        else if (current && !current->is_null()) p.base = *current;
        else errors.add(doc.where(pp) + ": expected a \"base\" (the model has no value at " + p.path + ")");
      } else if (pr.has("base")) {
        pr.error("base", "no \"base\" (only a one_at_a_time design has one)", pr.get("base"));
      }
      s.parameters.push_back(std::move(p));
    }
  }
  if (s.design == Design::zip && !s.parameters.empty())
    for (size_t i = 1; i < s.parameters.size(); ++i)
      if (s.parameters[i].values.size() != s.parameters[0].values.size())
        errors.add(s.parameters[i].where + ": expected " + std::to_string(s.parameters[0].values.size()) +
                   " values (as many as the first parameter, zip design), got " + std::to_string(s.parameters[i].values.size()));
  if (s.design == Design::grid) {
    double total = 1;
    for (const auto& p : s.parameters) total *= static_cast<double>(std::max<size_t>(1, p.values.size()));
    if (total > 1e6) errors.add(doc.where(r.path("parameters")) + ": expected at most 1000000 grid points, got " + json(total).dump());
  }

  std::set<std::string> factor_ids;
  if (const json* fs = r.array("factors", false)) {
    for (size_t i = 0; i < fs->size(); ++i) {
      const Pointer fp = r.path("factors") / i;
      ObjectReader fr(doc, (*fs)[i], fp, errors, {"id", "label", "overrides"});
      if (!fr.ok()) continue;
      Factor f;
      f.id = fr.string("id").value_or("");
      if (fr.has("id") && fr.get("id")->is_string()) {
        if (!column_name_ok(f.id) || f.id.front() == '.') fr.error("id", "a factor id of letters, digits, '_', '.' and '-'", fr.get("id"));
        else if (std::string lower = f.id; std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); }),
                 !factor_ids.insert(lower).second)
          // a factor id is part of its cases' folder names: letter case aside, as those are
          fr.error("id", "a factor id not used before (letter case aside: it names case folders)", fr.get("id"));
      }
      f.label = fr.string("label", false).value_or(f.id);
      if (const json* ov = fr.object("overrides", false))
        for (auto it = ov->begin(); it != ov->end(); ++it) {
          f.overrides.emplace_back(it.key(), it.value());
          f.sources.push_back(doc.where(fr.path("overrides") / it.key()));
        }
      s.factors.push_back(std::move(f));
    }
    if (fs->empty()) r.error("factors", "at least one factor (or no \"factors\")", fs);
  }

  // metrics: the claims vocabulary applied to each case; checked as the numbers of one claim
  if (const json* m = r.object("metrics", false)) {
    for (auto it = m->begin(); it != m->end(); ++it)
      if (!column_name_ok(it.key()) || kFixedColumns.count(it.key()) || names.count(it.key()))
        errors.add(doc.where(r.path("metrics") / it.key()) + ": expected a metric name of letters, digits, '_', '.' and '-' "
                   "not used by a parameter or sweep.csv's own columns, got \"" + it.key() + "\"");
    s.metrics = with_implied_case(*m);
    std::vector<std::pair<Pointer, std::string>> problems;
    check_cases(*m, Pointer(""), {""}, "no \"case\" (a sweep's metric is evaluated on each case)", problems);
    for (auto it = m->begin(); it != m->end(); ++it) {
      const json& v = it.value();
      if (v.is_object() && v.contains("metric") && v["metric"] == "counter")
        problems.push_back({Pointer("") / it.key() / "metric", "a metric of the series (sweep.csv has the solver's counters), got \"counter\""});
    }
    const json claim = json::array({{{"id", "m"}, {"statement", ""}, {"numbers", s.metrics}, {"test", true}}});
    for (const auto& [p, msg] : claims::validate(claim)) {
      const std::string ps = p.to_string();
      const std::string prefix = "/0/numbers";
      problems.push_back({Pointer(ps.rfind(prefix, 0) == 0 ? ps.substr(prefix.size()) : ""), msg});
    }
    for (const auto& [p, msg] : problems) {
      const Pointer full = Pointer(r.path("metrics").to_string() + p.to_string());
      errors.add(doc.where(full) + ": " + msg);
    }
  }
  if (const json* c = r.array("claims", false)) {
    std::set<std::string> allowed = factor_ids;
    if (s.factors.empty()) allowed.insert("");
    s.claims = with_implied_case(*c);
    std::vector<std::pair<Pointer, std::string>> problems = claims::validate(s.claims);
    check_cases(*c, Pointer(""), allowed,
                s.factors.empty() ? std::string("no \"case\" (a sweep without factors has one case per sample)")
                                  : "the id of one of the sweep's factors", problems);
    for (const auto& [p, msg] : problems) errors.add(doc.where(Pointer(r.path("claims").to_string() + p.to_string())) + ": " + msg);
  }

  if (const json* k = r.get("keep_series")) {
    const Pointer kp = r.path("keep_series");
    if (k->is_string() && (*k == "all" || *k == "none")) {
      s.keep.kind = *k == "all" ? KeepSeries::Kind::all : KeepSeries::Kind::none;
    } else if (k->is_object()) {
      ObjectReader kr(doc, *k, kp, errors, {"first", "extremes", "count"});
      if (kr.has("first") == kr.has("extremes")) {
        errors.add(doc.where(kp) + ": expected {\"first\": N} or {\"extremes\": METRIC, \"count\": K}");
      } else if (kr.has("first")) {
        s.keep.kind = KeepSeries::Kind::first;
        if (auto n = kr.integer("first", true, 0, 1000000)) s.keep.count = *n;
        if (kr.has("count")) kr.error("count", "no \"count\" with \"first\"", kr.get("count"));
      } else {
        s.keep.kind = KeepSeries::Kind::extremes;
        s.keep.metric = kr.string("extremes").value_or("");
        if (!s.keep.metric.empty() && !s.metrics.contains(s.keep.metric))
          kr.error("extremes", "the name of one of the sweep's metrics", kr.get("extremes"));
        s.keep.count = kr.integer("count", false, 1, 1000).value_or(1);
      }
    } else {
      errors.add(doc.where(kp) + ": expected \"all\", \"none\", {\"first\": N} or {\"extremes\": METRIC, \"count\": K}, got " + describe(k));
    }
  }
  if (const json* rv = r.get("render")) {
    if (rv->is_string() && (*rv == "all" || *rv == "none")) {
      s.render.kind = *rv == "all" ? RenderSelection::Kind::all : RenderSelection::Kind::none;
    } else if (rv->is_array() && std::all_of(rv->begin(), rv->end(), [](const json& x) { return x.is_string(); })) {
      s.render.kind = RenderSelection::Kind::cases;
      for (const auto& x : *rv) s.render.cases.push_back(x.get<std::string>());
    } else {
      r.error("render", "\"all\", \"none\" or a list of the sweep's case ids", rv);
    }
  }
  if (errors.size() != errors_before) return std::nullopt;
  return s;
}

}  // namespace talus::runner::sweep
