#include "runner/simulate.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "io/io.h"
#include "runner/model.h"

namespace talus::runner {

namespace {

constexpr double kRad = 180.0 / std::numbers::pi;

// shortest representation that reads back to the same double (exact and deterministic)
void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> cols = {
      "t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "energy", "latitude_deg", "longitude_deg",
      "constraint_norm", "kinetic", "potential", "stored", "damper_work", "energy_balance", "sigma_max_deg",
      "kappa_deg", "m_mr", "m_d", "euler_norm_dev"};
  return cols;
}

json counters_json(const core::SolverCounters& c) {
  return {{"nfe", c.nfe}, {"nfe_ls", c.nfe_ls}, {"nsteps", c.nsteps}, {"nje", c.nje},
          {"netf", c.netf}, {"nni", c.nni}, {"nncf", c.nncf}, {"bad_states", c.bad_states}};
}

CaseResult run_case(const CaseSpec& spec, const io::JsonDoc& model_doc, bool outputs, double horizon_s,
                    Progress* progress) {
  CaseResult res;
  res.study = spec.study;
  res.id = spec.id;
  res.horizon_s = horizon_s;
  Errors errors;
  auto model = build_model(model_doc, spec.model, errors);
  errors.throw_if_any();  // validated before the run; kept for direct callers
  core::System& sys = *model->system;
  sys.set_baumgarte(spec.baumgarte_alpha, spec.baumgarte_beta);
  sys.set_euler_stabilization(spec.euler_stabilization);
  res.model = model->resolved;

  const auto t0 = std::chrono::steady_clock::now();
  if (progress) { progress->horizon_s = horizon_s; progress->state = 1; }
  std::optional<core::CvodeIntegrator> integ;
  try {
    integ.emplace(sys, spec.solver);
    integ->set_stop(&io::interrupted);  // Ctrl-C also ends one long solver call (a cost run)
    const int nq = sys.nq(), n = integ->size(), ob = model->observe;
    const auto& cols = timeseries_columns();
    std::vector<double> ydot(static_cast<size_t>(n));
    core::State s;
    double e0_total = 0.0, e0_mech = 0.0;

    // one output row at the integrator's current state
    auto row = [&](double t, const double* y, bool first) {
      integ->rhs(t, y, ydot.data());  // accelerations, and Φ as a by-product
      core::make_state(sys.nb(), y, y + nq, t, s);
      const double cn = sys.last_phi().size() ? sys.last_phi().norm() : 0.0;
      const double kin = sys.kinetic_energy(s);
      const double pot = model->gravity ? model->gravity->potential_energy(s) : 0.0;
      const double stored = model->cone ? model->cone->potential_energy(s) : 0.0;
      const double work = y[n - 1];
      const double total = kin + pot + stored - work;
      if (first) { e0_total = total; e0_mech = kin + pot; }
      double euler_dev = 0.0;
      for (int k = 0; k < sys.nb(); ++k) {
        const Eigen::Map<const Eigen::Vector4d> p(y + 7 * k + 3);
        euler_dev = std::max(euler_dev, std::abs(p.norm() - 1.0));
      }
      core::ConeAngles ang;
      double m_mr = 0.0;
      if (model->cone) {
        ang = model->cone->angles(s);
        m_mr = model->cone->moment(s).norm();
      }
      const double m_d = model->damper ? model->damper->moment(s).norm() : 0.0;
      res.max_constraint_norm = std::max(res.max_constraint_norm, cn);
      res.euler_norm_max_dev = std::max(res.euler_norm_max_dev, euler_dev);
      res.euler_norm_drift = euler_dev;  // the last row's is kept
      const double balance = total - e0_total;
      res.energy_drift = std::max(res.energy_drift, std::abs(balance) / std::max(std::abs(e0_mech), 1e-300));
      ++res.rows;
      if (!outputs) return;
      const core::BodyState& b = s[ob];
      const double* a = ydot.data() + nq + 6 * ob;
      const double vals[] = {t, b.r.x(), b.r.y(), b.r.z(), b.rd.x(), b.rd.y(), b.rd.z(), a[0], a[1], a[2],
                             kin + pot, ang.sigma * kRad, ang.psi * kRad, cn, kin, pot, stored, work, balance,
                             ang.sigma_max * kRad, ang.kappa * kRad, m_mr, m_d, euler_dev};
      static_assert(sizeof vals / sizeof vals[0] == 24);
      for (size_t c = 0; c < cols.size(); ++c) {
        if (c) { res.timeseries_csv += ','; res.timeseries_sto += '\t'; }
        put(res.timeseries_csv, vals[c]);
        put(res.timeseries_sto, vals[c]);  // angles are already in degrees
      }
      res.timeseries_csv += '\n';
      res.timeseries_sto += '\n';
      put(res.poses_csv, t);
      for (int k = 0; k < sys.nb(); ++k) {
        for (int c = 0; c < 7; ++c) { res.poses_csv += ','; put(res.poses_csv, c < 3 ? s[k].r(c) : s[k].p(c - 3)); }
      }
      for (const auto& j : model->axis_joints) {
        const core::BodyState &bi = s[j.g.i], &bj = s[j.g.j];
        const Eigen::Vector3d v4[4] = {bj.point(j.g.sPj), bi.point(j.g.sPi), bj.A * j.g.sj, bi.A * j.g.si};
        for (const auto& v : v4)
          for (int c = 0; c < 3; ++c) { res.poses_csv += ','; put(res.poses_csv, v(c)); }
      }
      res.poses_csv += '\n';
    };

    if (outputs) {
      for (size_t c = 0; c < cols.size(); ++c) res.timeseries_csv += (c ? "," : "") + cols[c];
      res.timeseries_csv += '\n';
      res.poses_csv += "t";
      for (const auto& b : sys.bodies())
        for (const char* c : {".x", ".y", ".z", ".e0", ".e1", ".e2", ".e3"}) res.poses_csv += "," + b.name + c;
      for (const auto& j : model->axis_joints)
        for (const char* p : {".Pj", ".Pi", ".sj", ".si"})
          for (const char* c : {".x", ".y", ".z"}) res.poses_csv += "," + j.name + p + c;
      res.poses_csv += '\n';
    }
    row(0.0, integ->y(), true);
    if (outputs) {
      // reporting instants t_k = k h, computed from k (no accumulated rounding); the last is the horizon
      const long steps = std::lround(std::ceil(horizon_s / spec.report_step_s - 1e-9));
      for (long k = 1; k <= steps; ++k) {
        const double t = k == steps ? horizon_s : static_cast<double>(k) * spec.report_step_s;
        integ->advance_to(t);
        row(t, integ->y(), false);
        if ((k & 63) == 0) {
          if (progress) { progress->t = t; progress->rows = k; }
          if (io::interrupted()) {
            res.interrupted = true;
            throw core::SolverError("interrupted at t = " + std::to_string(t) + " s");
          }
        }
      }
    } else {
      integ->advance_to(horizon_s);
      row(horizon_s, integ->y(), false);
    }
    res.counters = integ->counters();
    res.ok = true;
  } catch (const core::SolverError& e) {
    res.ok = false;
    res.error = e.what();
    if (io::interrupted()) res.interrupted = true;
    if (integ) {
      try { res.counters = integ->counters(); } catch (const core::SolverError&) {}
    }
    // CVODE's code alone does not say why: name the cause talus knows of
    if (res.interrupted)
      res.error += " (interrupted)";
    else if (res.counters.bad_states > 0)
      res.error += " (the constraint equations were singular or nearly so in " + std::to_string(res.counters.bad_states) +
                   " evaluations of the accelerations: look for parallel or zero joint axes, redundant joints, or masses "
                   "and inertias too small for the solver tolerances)";
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) { progress->t = res.ok ? horizon_s : progress->t.load(); progress->state = res.ok ? 2 : 3; }
  if (outputs && res.ok) {
    std::string sto = "timeseries\nversion=1\nnRows=" + std::to_string(res.rows) + "\nnColumns=" +
                      std::to_string(timeseries_columns().size()) + "\ninDegrees=yes\nendheader\ntime";
    for (size_t c = 1; c < timeseries_columns().size(); ++c) sto += "\t" + timeseries_columns()[c];
    res.timeseries_sto = sto + "\n" + res.timeseries_sto;
  }
  return res;
}

}  // namespace talus::runner
