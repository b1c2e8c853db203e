// Speed of the numerics: for every case of an experiment file (default experiments/paper.json),
// the median over repetitions of wall and CPU time per case (outputs at the file's reporting step,
// and integration alone), CVODE's counters, the cost of one right-hand-side evaluation and that of
// building the case's model (loading, initial assembly, mobility; part of every run).
//   build/bench/sim_bench [EXPERIMENT] [REPETITIONS]
#include "talus_source_dir.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include "core/cvode_integrator.h"
#include "bench/timing.h"
#include "runner/experiment.h"
#include "runner/model.h"
#include "runner/simulate.h"

namespace {

using talus::bench::median;
using talus::bench::cpu_now;
}  // namespace

int main(int argc, char** argv) {
  const char* file = argc > 1 && argv[1][0] ? argv[1] : TALUS_SOURCE_DIR "/experiments/paper.json";
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  const auto ex = talus::runner::load_experiment(file);
  std::printf("%-34s %9s %9s %9s %9s %8s %8s %7s %10s %9s\n", "case", "wall_s", "cpu_s", "cpu_int_s", "nfe", "nfe_ls",
              "steps", "nje", "rhs_us", "model_ms");
  double total_cpu = 0.0;
  for (const auto* c : ex.all_cases()) {
    std::vector<double> wall, cpu, cpu_int;
    talus::runner::CaseResult r;
    for (int k = 0; k < reps; ++k) {
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = cpu_now();
      r = talus::runner::run_case(*c, ex.model_doc, true, c->horizon_s);
      cpu.push_back(cpu_now() - c0);
      wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
      const double c1 = cpu_now();
      talus::runner::run_case(*c, ex.model_doc, false, c->horizon_s);
      cpu_int.push_back(cpu_now() - c1);
    }
    // one RHS evaluation at the initial state, timed over many calls; the model's building
    talus::runner::Errors errors;
    std::vector<double> build;
    for (int k = 0; k < std::max(reps, 5); ++k) {
      const double b0 = cpu_now();
      auto m = talus::runner::build_model(ex.model_doc, c->model, errors);
      build.push_back(cpu_now() - b0);
    }
    auto model = talus::runner::build_model(ex.model_doc, c->model, errors);
    talus::core::CvodeIntegrator integ(*model->system, c->solver);
    // the right-hand side the integrator calls (of the Cartesian or the joint coordinates, as the case sets)
    std::vector<double> ydot(static_cast<size_t>(integ.integrated_size()));
    const int n = 20000;
    const double c2 = cpu_now();
    for (int i = 0; i < n; ++i) integ.eval(0.0, integ.integrated_state(), ydot.data());
    const double rhs_us = (cpu_now() - c2) / n * 1e6;
    total_cpu += median(cpu);
    std::printf("%-34s %9.4f %9.4f %9.4f %9ld %8ld %8ld %7ld %10.2f %9.2f\n", c->dir().c_str(), median(wall), median(cpu),
                median(cpu_int), r.counters.nfe, r.counters.nfe_ls, r.counters.nsteps, r.counters.nje, rhs_us, 1e3 * median(build));
  }
  std::printf("total CPU of all cases (median per case, summed): %.3f s\n", total_cpu);
  return 0;
}
