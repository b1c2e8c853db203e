// How the cost of a run grows with the size of the model: spatial chains of N rods on spherical
// joints (N = 2, 5, 10, 20, 40 by default), hanging from a fixed base, released horizontal along x
// with the last rod's end moving at 1 m/s along y (projected onto what the joints allow), gravity
// -z, 3 s. For each N and each configuration (integration method, dense or sparse Schur
// complement, docs/equations.md) it prints the CVODE counters (steps, RHS evaluations, the RHS
// evaluations of the linear solver: the difference-quotient Jacobians of bdf, the Jacobian-times-
// vector products of bdf_krylov; Jacobian evaluations; GMRES iterations), the wall and CPU time,
// the cost per step (CPU time / steps) and the error of the free end's centre of mass against a
// tight reference (rtol = atol = 1e-13, --reference's method, sparse, computed once per N; the
// largest distance over the instants every 0.01 s), then the growth exponents of the cost per step
// between successive N and their least-squares fit over all N (docs/benchmarks.md, "Scaling").
// Usage: scaling_bench [--n 2,5,10,20,40] [--rtol 1e-10] [--configs bdf-sparse,bdf_krylov-sparse,adams-sparse,adams-sparse@1e-12]
//                      [--reference bdf|adams|bdf_krylov] [--krylov-dim K] [--no-reference]
//   (a config METHOD-dense|sparse[@TOL]; METHOD a solver method name of core/cvode_integrator.h, or dp5, verner)
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/cvode_integrator.h"
#include "io/io.h"
#include "runner/model.h"

namespace {

using Clock = std::chrono::steady_clock;
using talus::runner::json;
constexpr double kLength = 0.2, kMass = 0.5, kHorizon = 3.0, kStep = 0.01;

json chain(int n) {
  json bodies = json::array({{{"name", "base"}, {"mass_kg", 1.0}, {"inertia_kg_m2", {2e-4, 2e-4, 2e-4}},
                              {"position_m", {0, 0, 0}}, {"euler_parameters", {1, 0, 0, 0}}}});
  json joints = json::array({{{"name", "base_fixed"}, {"type", "ground_fixed"}, {"body", "base"}}});
  const double axial = kMass * 0.03 * 0.03 / 2.0, transverse = kMass * (kLength * kLength / 12.0 + 0.03 * 0.03 / 4.0);
  for (int k = 1; k <= n; ++k) {
    json b = {{"name", "rod" + std::to_string(k)}, {"mass_kg", kMass}, {"length_m", kLength},
              {"inertia_kg_m2", {axial, transverse, transverse}}, {"position_m", {(k - 0.5) * kLength, 0.0, 0.0}},
              {"euler_parameters", {1, 0, 0, 0}}};
    if (k == n) b["velocity_m_s"] = {0.0, 0.5, 0.0}, b["angular_velocity_rad_s"] = {0.0, 0.0, 2.5};
    bodies.push_back(b);
    joints.push_back({{"name", "joint" + std::to_string(k)}, {"type", "spherical"}, {"body_i", "rod" + std::to_string(k)},
                      {"body_j", k == 1 ? "base" : "rod" + std::to_string(k - 1)}, {"point_m", {(k - 1) * kLength, 0.0, 0.0}}});
  }
  return {{"name", "chain"}, {"gravity_m_s2", {0, 0, -9.81}}, {"observe", "rod" + std::to_string(n)},
          {"bodies", bodies}, {"joints", joints}, {"forces", json::array({{{"type", "gravity"}}})}};
}

struct Config {
  std::string name;
  talus::core::Method method;
  talus::core::SchurSolver schur;
  double tol = 0.0;  // 0: --rtol
};
int g_krylov_dim = 0;  // --krylov-dim (0: the integrator's default)

struct Result {
  talus::core::SolverCounters c;
  double wall = 0.0, cpu = 0.0;
  std::vector<talus::core::Vec3> end;  // the last rod's centre of mass every kStep
};

Result run(int n, const Config& cfg, double tol) {
  const json model = chain(n);
  const talus::io::JsonDoc doc = talus::io::JsonDoc::parse(model.dump(), "chain.json");
  talus::runner::Errors errors;
  auto m = talus::runner::build_model(doc, doc.root(), errors);
  errors.throw_if_any();
  talus::core::System& sys = *m->system;
  sys.set_schur_solver(cfg.schur);
  talus::core::SolverSettings st;
  st.method = cfg.method;
  st.rtol = st.atol = tol;
  st.max_order = cfg.method == talus::core::Method::kAdams ? 12 : 5;
  st.krylov_max_dim = g_krylov_dim;
  Result r;
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  talus::core::CvodeIntegrator integ(sys, st);
  const int steps = static_cast<int>(std::lround(kHorizon / kStep));
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) integ.advance_to(k * kStep);
    const double* y = integ.y();
    r.end.emplace_back(y[7 * n], y[7 * n + 1], y[7 * n + 2]);
  }
  r.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  r.c = integ.counters();
  return r;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

bool method_of(const std::string& name, talus::core::Method& out) {
  for (auto k : talus::core::kMethods)
    if (name == talus::core::method_name(k)) {
      out = k;
      return true;
    }
  if (name != "dp5" && name != "verner") return false;
  out = name == "dp5" ? talus::core::Method::kErkDormandPrince : talus::core::Method::kErkVerner;
  return true;
}

// the least-squares slope of log y against log x
double fitted_exponent(const std::vector<int>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (size_t k = 0; k < x.size(); ++k) {
    const double lx = std::log(double(x[k])), ly = std::log(y[k]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {2, 5, 10, 20, 40};
  double rtol = 1e-10;
  bool reference = true;
  talus::core::Method ref_method = talus::core::Method::kBdf;
  std::vector<std::string> names = {"bdf-sparse", "bdf_krylov-sparse", "adams-sparse"};
  const char* usage =
      "usage: scaling_bench [--n 2,5,10,20,40] [--rtol 1e-10] [--configs bdf-sparse,bdf_krylov-sparse,adams-sparse] "
      "[--reference bdf|adams|bdf_krylov] [--krylov-dim K] [--no-reference]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--n" && i + 1 < argc) {
      sizes.clear();
      for (const auto& v : split(argv[++i])) sizes.push_back(std::stoi(v));
    } else if (a == "--rtol" && i + 1 < argc) rtol = std::stod(argv[++i]);
    else if (a == "--configs" && i + 1 < argc) names = split(argv[++i]);
    else if (a == "--no-reference") reference = false;
    else if (a == "--krylov-dim" && i + 1 < argc) g_krylov_dim = std::stoi(argv[++i]);
    else if (a == "--reference" && i + 1 < argc && method_of(argv[i + 1], ref_method)) ++i;
    else {
      std::fputs(usage, stderr);
      return 64;
    }
  }
  std::vector<Config> configs;
  for (const auto& nm : names) {
    const auto at = nm.find('@');
    const std::string base = nm.substr(0, at);
    const auto dash = base.find('-');
    const std::string meth = base.substr(0, dash), la = dash == std::string::npos ? "" : base.substr(dash + 1);
    Config c{nm, talus::core::Method::kBdf, la == "dense" ? talus::core::SchurSolver::kDense : talus::core::SchurSolver::kSparse,
             at == std::string::npos ? 0.0 : std::stod(nm.substr(at + 1))};
    if (!method_of(meth, c.method)) {
      std::fprintf(stderr, "scaling_bench: unknown method \"%s\" in config \"%s\"\n%s", meth.c_str(), nm.c_str(), usage);
      return 64;
    }
    configs.push_back(c);
  }
  std::printf("chains of N rods on spherical joints, %.0f s, rtol = atol = %g; error: the free end's centre of mass against "
              "%s, sparse, at rtol = atol = 1e-13; us/step: CPU time per step\n", kHorizon, rtol, talus::core::method_name(ref_method));
  std::printf("%-20s %4s %8s %9s %9s %6s %8s %6s %9s %9s %10s %11s\n", "config", "N", "steps", "RHS", "RHS(LS)", "Jac", "lin_it",
              "lin_cf", "wall_s", "cpu_s", "us/step", "error_m");
  std::map<int, Result> refs;
  for (const Config& cfg : configs) {
    std::vector<double> per_step;
    for (int n : sizes) {
      const Result r = run(n, cfg, cfg.tol > 0.0 ? cfg.tol : rtol);
      double err = NAN;
      if (reference) {
        if (!refs.count(n)) refs[n] = run(n, {"ref", ref_method, talus::core::SchurSolver::kSparse}, 1e-13);
        const Result& ref = refs[n];
        err = 0.0;
        for (size_t k = 0; k < r.end.size(); ++k) err = std::max(err, (r.end[k] - ref.end[k]).norm());
      }
      const double us = 1e6 * r.cpu / static_cast<double>(std::max(1L, r.c.nsteps));
      per_step.push_back(us);
      std::printf("%-20s %4d %8ld %9ld %9ld %6ld %8ld %6ld %9.3f %9.3f %10.1f %11.3e\n", cfg.name.c_str(), n, r.c.nsteps, r.c.nfe,
                  r.c.nfe_ls, r.c.nje, r.c.nli, r.c.nlcf, r.wall, r.cpu, us, err);
      std::fflush(stdout);
    }
    std::printf("%-20s cost per step grows like N^p:", cfg.name.c_str());
    for (size_t k = 1; k < sizes.size(); ++k)
      std::printf("  %d->%d p = %.2f", sizes[k - 1], sizes[k],
                  std::log(per_step[k] / per_step[k - 1]) / std::log(double(sizes[k]) / sizes[k - 1]));
    if (sizes.size() >= 2) std::printf("  fitted over all N: p = %.2f", fitted_exponent(sizes, per_step));
    std::printf("\n");
  }
  return 0;
}
