#include "runner/run.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <mutex>
#include <thread>

#include <Eigen/Core>
#include <spdlog/spdlog.h>
#include <sundials/sundials_config.h>

#include "runner/findings.h"
#include "runner/simulate.h"

namespace talus::runner {

namespace {

bool selected(const CaseSpec& c, const RunOptions& opt) {
  if (!opt.studies.empty() && std::find(opt.studies.begin(), opt.studies.end(), c.study) == opt.studies.end()) return false;
  if (opt.cases.empty()) return true;
  for (const auto& f : opt.cases)
    if (f == c.id || f == c.dir()) return true;
  return false;
}

// runs fn(i) for i in [0, n) on `jobs` threads; results go into per-index slots, so the output
// does not depend on the schedule
template <class F>
void parallel_for(size_t n, int jobs, F fn) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next++) < n;) fn(i);
  };
  const size_t threads = std::min<size_t>(n, static_cast<size_t>(std::max(1, jobs)));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

std::string num(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10);
  return std::string(buf, r.ptr);
}

json case_entry(const CaseSpec& c, const CaseResult& r) {
  json e = {{"study", c.study}, {"case", c.id}, {"label", c.label}, {"dir", c.dir()},
            {"status", r.ok ? "ok" : "failed"}, {"horizon_s", r.horizon_s}, {"report_step_s", c.report_step_s},
            {"solver", {{"method", "CVODE BDF, dense direct linear solver, difference-quotient Jacobian"},
                        {"rtol", c.solver.rtol}, {"atol", c.solver.atol}, {"max_order", c.solver.max_order},
                        {"max_steps", c.solver.max_steps}, {"max_step_s", c.solver.max_step},
                        {"baumgarte_alpha", c.baumgarte_alpha}, {"baumgarte_beta", c.baumgarte_beta},
                        {"euler_stabilization_per_s", c.euler_stabilization}}},
            {"counters", counters_json(r.counters)}, {"wall_s", r.wall_s},
            {"max_constraint_norm", r.max_constraint_norm}, {"energy_drift", r.energy_drift},
            {"euler_norm_drift", r.euler_norm_drift}, {"rows", r.rows}};
  if (!r.ok) e["error"] = r.error;
  return e;
}

}  // namespace

std::vector<const CaseSpec*> select_cases(const Experiment& ex, const RunOptions& opt) {
  std::vector<const CaseSpec*> out;
  size_t k = 0;
  for (const CaseSpec* c : ex.all_cases()) {
    if (!selected(*c, opt)) continue;
    if (static_cast<int>(k++ % static_cast<size_t>(opt.shard_count)) == opt.shard_index) out.push_back(c);
  }
  return out;
}

RunSummary run_experiment(const Experiment& ex, const std::filesystem::path& dir, const RunOptions& opt) {
  RunSummary sum;
  io::write_file(dir / "experiment.json", ex.text);
  const auto cases = select_cases(ex, opt);

  // the main runs, then the cost runs (each configuration of the cost studies, without outputs)
  std::vector<CaseResult> results(cases.size());
  std::vector<std::pair<const CaseSpec*, double>> cost_jobs;
  if (opt.cost)
    for (const CaseSpec* c : cases)
      if (std::find(ex.cost_studies.begin(), ex.cost_studies.end(), c->study) != ex.cost_studies.end())
        for (double h : ex.cost_horizons_s) cost_jobs.emplace_back(c, h);
  std::vector<CaseResult> cost(cost_jobs.size());
  std::mutex log_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  parallel_for(cases.size() + cost_jobs.size(), opt.jobs, [&](size_t i) {
    if (i < cases.size()) {
      const CaseSpec& c = *cases[i];
      results[i] = run_case(c, ex.model_doc, true, c.horizon_s);
      std::lock_guard lock(log_mutex);
      const CaseResult& r = results[i];
      if (r.ok)
        spdlog::info("{}: {} s in {:.3f} s wall, {} RHS evaluations (+{} for Jacobians), {} steps, max |Phi| {:.2e}",
                     c.dir(), c.horizon_s, r.wall_s, r.counters.nfe, r.counters.nfe_ls, r.counters.nsteps,
                     r.max_constraint_norm);
      else
        spdlog::error("{}: failed: {}", c.dir(), r.error);
    } else {
      const auto& [c, h] = cost_jobs[i - cases.size()];
      cost[i - cases.size()] = run_case(*c, ex.model_doc, false, h);
    }
  });
  sum.numerics_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  json jcases = json::array();
  for (size_t i = 0; i < cases.size(); ++i) {
    const CaseSpec& c = *cases[i];
    const CaseResult& r = results[i];
    ++sum.cases;
    const auto cdir = dir / c.study / c.id;
    std::filesystem::create_directories(cdir);
    io::write_file(cdir / "model.json", r.model.dump(2) + "\n");
    if (r.ok) {
      io::write_file(cdir / "timeseries.csv", r.timeseries_csv);
      io::write_file(cdir / "timeseries.sto", r.timeseries_sto);
      io::write_file(cdir / "poses.csv", r.poses_csv);
    } else {
      ++sum.failed;
    }
    jcases.push_back(case_entry(c, r));
  }
  std::string cost_csv = "study,case,horizon_s,nfe,nfe_ls,nsteps,nje,netf,nni,nncf,wall_s,status\n";
  json jcost = json::array();
  for (size_t i = 0; i < cost.size(); ++i) {
    const CaseSpec& c = *cost_jobs[i].first;
    const CaseResult& r = cost[i];
    const auto& k = r.counters;
    cost_csv += c.study + "," + c.id + "," + num(r.horizon_s) + "," + std::to_string(k.nfe) + "," +
                std::to_string(k.nfe_ls) + "," + std::to_string(k.nsteps) + "," + std::to_string(k.nje) + "," +
                std::to_string(k.netf) + "," + std::to_string(k.nni) + "," + std::to_string(k.nncf) + "," +
                num(r.wall_s) + "," + (r.ok ? "ok" : "failed") + "\n";
    json e = {{"study", c.study}, {"case", c.id}, {"horizon_s", r.horizon_s}, {"status", r.ok ? "ok" : "failed"},
              {"counters", counters_json(k)}, {"wall_s", r.wall_s}};
    if (!r.ok) e["error"] = r.error;
    jcost.push_back(e);
  }
  if (opt.cost) io::write_file(dir / "cost.csv", cost_csv);

  json manifest = {
      {"program", {{"name", "talus"}, {"version", TALUS_VERSION}}},
      {"libraries", {{"sundials", SUNDIALS_VERSION},
                     {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION)},
                     {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}},
      {"experiment", {{"file", ex.file.filename().string()}, {"name", ex.name}, {"sha256", ex.sha256}}},
      {"render_settings", ex.render},
      {"shard", {{"index", opt.shard_index}, {"count", opt.shard_count}}},
      {"numerics_wall_s", sum.numerics_wall_s},
      {"cases", jcases},
      {"cost", jcost}};
  io::write_file(dir / "manifest.json", manifest.dump(2) + "\n");
  io::write_file(dir / "findings.json", evaluate_findings(dir).dump(2) + "\n");
  return sum;
}

}  // namespace talus::runner
