// Integration methods side by side on every case of an experiment whose model the joint-coordinate
// reference covers (by default experiments/paper.json, its 5-s cases): for each method of core/cvode_integrator.h and two tolerances, the
// wall time of a whole run without outputs (a cost run), its RHS evaluations, and the max distance
// of the observed centre of mass from the joint-coordinate reference of
// tests/core/joint_coordinate_model.h (smooth cases: RK4 h = 2.5e-5 s; cone cases: adaptive RK4,
// tolerance 1e-13). The fixed-step RK4 in joint coordinates at h = 1e-3 s (the report step) is
// timed and measured the same way, as the reference method that a Cartesian method is compared to.
// Usage: integrator_bench [experiment.json]   (default: the source tree's experiments/paper.json)
#include "talus_source_dir.h"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "runner/experiment.h"
#include "runner/simulate.h"
#include "tests/core/joint_coordinate_model.h"

namespace {

using talus::jc::V3;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<V3> parse_com(const std::string& csv) {
  std::vector<V3> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    char* end = nullptr;
    double v[4];
    for (double& x : v) {
      x = std::strtod(p, &end);
      p = end + 1;
    }
    out.emplace_back(v[1], v[2], v[3]);
  }
  return out;
}

double max_distance(const std::vector<V3>& a, const std::vector<V3>& b, size_t stride_b = 1) {
  if (a.empty() || (a.size() - 1) * stride_b + 1 != b.size()) return INFINITY;
  double d = 0.0;
  for (size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k * stride_b]).norm());
  return d;
}

talus::jc::Options options_of(const talus::runner::CaseSpec& c) {
  talus::jc::Options o;
  for (const auto& j : c.model["joints"])
    if (j.contains("link_length_m")) o.link_length = j.value("link_length_m", 0.0);
  for (const auto& f : c.model["forces"]) {
    if (f["type"] == "rom_cone") o.cone = f.value("enabled", true);
    if (f["type"] == "joint_damper") o.damper = f.value("enabled", true);
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  using talus::core::Method;
  const std::string file = argc > 1 ? argv[1] : TALUS_SOURCE_DIR "/experiments/paper.json";
  const auto exp = talus::runner::load_experiment(file);
  std::printf("integration methods on the 5-s cases of %s\n", file.c_str());
  std::printf("%-30s %-22s %7s %9s %8s %8s %11s\n", "case", "method", "rtol", "wall s", "nfe", "nfe_ls", "error m");
  for (const auto* c : exp.all_cases()) {
    const talus::jc::Options o = options_of(*c);
    const talus::jc::FootModel m(o);
    const long n_out = std::lround(c->horizon_s / c->report_step_s);
    auto com_of = [&](const talus::jc::Trajectory& tr) {
      std::vector<V3> out;
      for (const auto& y : tr.y) out.push_back(m.com(y));
      return out;
    };
    const auto fine = o.cone ? talus::jc::integrate_adaptive(m, c->report_step_s, n_out, 1e-13)
                             : talus::jc::integrate_rk4(m, c->report_step_s, n_out, static_cast<int>(std::lround(c->report_step_s / 2.5e-5)));
    const std::vector<V3> ref = com_of(fine);
    // the fixed-step RK4 reference method: one step per report step
    auto t0 = Clock::now();
    const auto rk4 = talus::jc::integrate_rk4(m, c->report_step_s, n_out, 1);
    const double rk4_s = seconds_since(t0);
    std::printf("%-30s %-22s %7s %9.4f %8ld %8s %11.3e\n", c->dir().c_str(), "RK4 joint coordinates", "h=1ms", rk4_s, 4 * n_out, "-",
                max_distance(com_of(rk4), ref));
    for (Method me : talus::core::kMethods) {
      for (double tol : {1e-8, 1e-10}) {
        talus::runner::CaseSpec spec = *c;
        spec.solver.method = me;
        spec.solver.rtol = spec.solver.atol = tol;
        t0 = Clock::now();
        const auto cost = talus::runner::run_case(spec, exp.model_doc, false, c->horizon_s);
        const double wall = seconds_since(t0);
        const auto res = talus::runner::run_case(spec, exp.model_doc, true, c->horizon_s);
        const double err = res.ok ? max_distance(parse_com(res.timeseries_csv), ref) : INFINITY;
        std::printf("%-30s %-22s %7.0e %9.4f %8ld %8ld %11.3e%s\n", "", talus::core::method_name(me), tol, wall, cost.counters.nfe,
                    cost.counters.nfe_ls, err, cost.ok ? "" : "  (failed)");
      }
    }
  }
  std::printf("\nwall s: a whole case without outputs (model building, assembly, integration); error: the max distance of the\n"
              "observed centre of mass from the fine joint-coordinate reference at the report instants (with outputs)\n");
  return 0;
}
