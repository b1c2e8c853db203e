// Integration methods side by side on every case of an experiment whose model the joint-coordinate
// reference covers (by default experiments/paper.json, its 5-s cases): for each method of
// core/cvode_integrator.h (Adams also with its own highest order, 12) and six tolerances (1e-7 to 1e-12), the
// time of a whole run without outputs (a cost run: model building, assembly, integration; the
// median of REPETITIONS runs, thread CPU time and wall), its RHS evaluations, and the max distance
// of the observed centre of mass from the joint-coordinate reference of
// tests/core/joint_coordinate_model.h (smooth cases: RK4 h = 2.5e-5 s; cone cases: adaptive RK4,
// tolerance 1e-13). Each method runs in the Cartesian formulation and, for the methods that fit
// it, in talus's joint-coordinate formulation ("coordinates": "joint", core/joint_space.h). The
// fixed-step RK4 in joint coordinates at h = 1e-3 s (the report step) is timed and measured the
// same way, as the reference method that talus's methods are compared to; per case the fastest run
// whose error is at most RK4's is named with its time ratio.
// Usage: integrator_bench [experiment.json] [REPETITIONS (3)]   (default: the source tree's experiments/paper.json)
#include "talus_source_dir.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "bench/timing.h"
#include "runner/experiment.h"
#include "runner/simulate.h"
#include "tests/core/joint_coordinate_model.h"

namespace {

using talus::bench::median;
using talus::bench::cpu_now;

using talus::jc::V3;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }



struct Timing {
  double cpu = 0.0, wall = 0.0;  // medians
};

// the medians of reps calls of f
template <class F>
Timing timed(int reps, F&& f) {
  std::vector<double> cpu, wall;
  for (int k = 0; k < reps; ++k) {
    const double c0 = cpu_now();
    const auto t0 = Clock::now();
    f();
    cpu.push_back(cpu_now() - c0);
    wall.push_back(seconds_since(t0));
  }
  return {median(cpu), median(wall)};
}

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
  const std::string file = argc > 1 && argv[1][0] ? argv[1] : TALUS_SOURCE_DIR "/experiments/paper.json";
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const auto exp = talus::runner::load_experiment(file);
  std::printf("integration methods on the 5-s cases of %s (medians of %d runs)\n", file.c_str(), reps);
  std::printf("%-30s %-22s %7s %9s %9s %9s %8s %8s %11s %7s\n", "case", "method", "rtol", "CPU s", "wall s", "integ s", "nfe",
              "nfe_ls", "error m", "/RK4");
  struct Variant {
    Method method;
    int max_order;  // 0: the experiment's
    const char* label;
    talus::core::Coordinates coordinates = talus::core::Coordinates::kCartesian;
  };
  const auto joint = talus::core::Coordinates::kJoint;
  const Variant variants[] = {{Method::kBdf, 0, "bdf"},
                              {Method::kBdfKrylov, 0, "bdf_krylov"},
                              {Method::kAdams, 0, "adams"},
                              {Method::kAdams, 12, "adams, max_order 12"},
                              {Method::kErkDormandPrince, 0, "erk_dormand_prince_5"},
                              {Method::kErkVerner, 0, "erk_verner_8"},
                              {Method::kErkFehlberg, 0, "erk_fehlberg_8"},
                              {Method::kBdf, 0, "joint: bdf", joint},
                              {Method::kAdams, 12, "joint: adams, order 12", joint},
                              {Method::kErkDormandPrince, 0, "joint: erk_dormand_pr", joint},
                              {Method::kErkVerner, 0, "joint: erk_verner_8", joint},
                              {Method::kErkFehlberg, 0, "joint: erk_fehlberg_8", joint}};
  struct Best {
    std::string case_dir, label;
    double tol = 0, ratio = INFINITY, err = 0, rk4_err = 0, rk4_cpu = 0, cpu = 0;
  };
  std::vector<Best> summary;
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
    talus::jc::Trajectory rk4;
    const Timing rk4_t = timed(std::max(5, reps), [&] { rk4 = talus::jc::integrate_rk4(m, c->report_step_s, n_out, 1); });
    const double rk4_err = max_distance(com_of(rk4), ref);
    std::printf("%-30s %-22s %7s %9.4f %9.4f %9.4f %8ld %8s %11.3e %7s\n", c->dir().c_str(), "RK4 joint coordinates", "h=1ms",
                rk4_t.cpu, rk4_t.wall, rk4_t.wall, 4 * n_out, "-", rk4_err, "1.00");
    Best best{c->dir(), "", 0, INFINITY, 0, rk4_err, rk4_t.cpu, 0};
    for (const Variant& va : variants) {
      for (double tol : {1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12}) {
        talus::runner::CaseSpec spec = *c;
        spec.solver.method = va.method;
        spec.solver.coordinates = va.coordinates;
        if (va.max_order > 0) spec.solver.max_order = va.max_order;
        spec.solver.rtol = spec.solver.atol = tol;
        talus::runner::CaseResult cost;
        std::vector<double> integ;  // the integration alone (run_case's wall_s: after the model's building)
        const Timing t = timed(reps, [&] {
          cost = talus::runner::run_case(spec, exp.model_doc, false, c->horizon_s);
          integ.push_back(cost.wall_s);
        });
        const auto res = talus::runner::run_case(spec, exp.model_doc, true, c->horizon_s);
        const double err = res.ok ? max_distance(parse_com(res.timeseries_csv), ref) : INFINITY;
        const double ratio = t.cpu / rk4_t.cpu;
        std::printf("%-30s %-22s %7.0e %9.4f %9.4f %9.4f %8ld %8ld %11.3e %7.2f%s\n", "", va.label, tol, t.cpu, t.wall, median(integ),
                    cost.counters.nfe, cost.counters.nfe_ls, err, ratio, cost.ok ? "" : "  (failed)");
        if (cost.ok && res.ok && err <= rk4_err && ratio < best.ratio) {
          best.label = va.label;
          best.tol = tol;
          best.ratio = ratio;
          best.err = err;
          best.cpu = t.cpu;
        }
      }
    }
    summary.push_back(best);
  }
  std::printf("\nCPU s, wall s: a whole case without outputs (model building, assembly, integration), medians; integ s: its\n"
              "integration alone (wall, after the model's building); error: the max distance of the observed centre of mass\n"
              "from the fine joint-coordinate reference at the report instants (with outputs); /RK4: CPU time over the\n"
              "joint-coordinate RK4's.\n\n");
  std::printf("fastest run at RK4's error or better (target: <= 2x RK4's time; \"joint:\" the joint-coordinate formulation):\n");
  std::printf("%-30s %11s %9s %-22s %7s %11s %9s %7s\n", "case", "RK4 error", "RK4 CPU", "method", "rtol", "error m", "CPU s", "/RK4");
  for (const Best& b : summary) {
    if (b.label.empty()) {
      std::printf("%-30s %11.3e %9.4f %-22s\n", b.case_dir.c_str(), b.rk4_err, b.rk4_cpu, "(none reaches RK4's error)");
      continue;
    }
    std::printf("%-30s %11.3e %9.4f %-22s %7.0e %11.3e %9.4f %7.2f\n", b.case_dir.c_str(), b.rk4_err, b.rk4_cpu, b.label.c_str(), b.tol,
                b.err, b.cpu, b.ratio);
  }
  return 0;
}
