#include "core/system.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace talus::core {

int System::add_body(Body b) {
  pattern_nc_ = -1;
  bodies_.push_back(std::move(b));
  return nb() - 1;
}

void System::add_constraint(std::unique_ptr<Constraint> c) {
  pattern_nc_ = -1;
  rows_.push_back(nc_);
  nc_ += c->rows();
  rheonomic_ |= c->rheonomic();
  constraints_.push_back(std::move(c));
}

void System::add_force(std::unique_ptr<ForceElement> f) {
  if (f->dissipative()) work_slot_.push_back(forces_.size());
  forces_.push_back(std::move(f));
}

int System::work_slot(size_t f) const {
  for (size_t k = 0; k < work_slot_.size(); ++k)
    if (work_slot_[k] == f) return static_cast<int>(k);
  return -1;
}

void System::dissipated_powers(const State& s, double* out) const {
  out[0] = 0.0;
  for (size_t k = 0; k < work_slot_.size(); ++k) {
    const ForceElement& f = *forces_[work_slot_[k]];
    out[k] = f.enabled ? f.dissipated_power(s) : 0.0;
  }
}

void System::initial_coordinates(Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  q.resize(nq());
  v.resize(nv());
  for (int k = 0; k < nb(); ++k) {
    const Body& b = bodies_[static_cast<size_t>(k)];
    q.segment<3>(7 * k) = b.r0;
    q.segment<4>(7 * k + 3) = b.p0 / b.p0.norm();
    v.segment<3>(6 * k) = b.v0;
    v.segment<3>(6 * k + 3) = b.w0;
  }
}

void System::set_initial_coordinates(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  for (int k = 0; k < nb(); ++k) {
    Body& b = bodies_[static_cast<size_t>(k)];
    b.r0 = q.segment<3>(7 * k);
    b.p0 = q.segment<4>(7 * k + 3);
    b.v0 = v.segment<3>(6 * k);
    b.w0 = v.segment<3>(6 * k + 3);
  }
}

void System::assemble(const State& s, Eigen::VectorXd& phi, Eigen::MatrixXd& D, Eigen::VectorXd& gamma) const {
  phi.resize(nc_);
  gamma.resize(nc_);
  D.setZero(nc_, nv());
  for (size_t c = 0; c < constraints_.size(); ++c) {
    const int r = rows_[c], m = constraints_[c]->rows();
    constraints_[c]->phi(s, phi.segment(r, m));
    constraints_[c]->jacobian(s, D.middleRows(r, m));
    constraints_[c]->gamma(s, gamma.segment(r, m));
  }
}

void System::update_phi(const State& s) {
  phi_.resize(nc_);
  for (size_t c = 0; c < constraints_.size(); ++c) constraints_[c]->phi(s, phi_.segment(rows_[c], constraints_[c]->rows()));
}

void System::phi_t(const State& s, Eigen::VectorXd& out) const {
  out.setZero(nc_);
  for (size_t c = 0; c < constraints_.size(); ++c)
    if (constraints_[c]->rheonomic()) constraints_[c]->phi_t(s, out.segment(rows_[c], constraints_[c]->rows()));
}

void System::applied_forces(const State& s, Eigen::VectorXd& g) const {
  g.setZero(nv());
  for (const auto& f : forces_)
    if (f->enabled) f->add_forces(s, g);
  for (int k = 0; k < nb(); ++k) {
    // gyroscopic term -ω̃ J ω with J = A J' Aᵀ
    const BodyState& b = s[k];
    const Vec3 Jw = b.A * bodies_[static_cast<size_t>(k)].inertia.cwiseProduct(b.A.transpose() * b.w);
    g.segment<3>(6 * k + 3) -= b.w.cross(Jw);
  }
}

namespace {

// S = L Lᵀ in place on the lower triangle of the column-major A (right-looking: each column scaled,
// then subtracted from the trailing columns, the inner loops running down contiguous columns);
// false at the first pivot that is not positive. lmin, lmax: the extremes of L's diagonal.
bool cholesky_in_place(Eigen::MatrixXd& A, double& lmin, double& lmax) {
  const int n = static_cast<int>(A.rows());
  double* a = A.data();
  for (int j = 0; j < n; ++j) {
    double* cj = a + static_cast<ptrdiff_t>(j) * n;
    const double d = cj[j];
    if (!(d > 0.0)) return false;
    const double l = std::sqrt(d);
    cj[j] = l;
    if (j == 0) lmin = lmax = l;
    lmin = std::min(lmin, l);
    lmax = std::max(lmax, l);
    for (int i = j + 1; i < n; ++i) cj[i] /= l;
    for (int c = j + 1; c < n; ++c) {
      const double f = cj[c];
      double* cc = a + static_cast<ptrdiff_t>(c) * n;
      for (int i = c; i < n; ++i) cc[i] -= f * cj[i];
    }
  }
  return true;
}

// x := (L Lᵀ)⁻¹ x with L the lower triangle of the column-major L
void cholesky_solve(const Eigen::MatrixXd& L, Eigen::VectorXd& x) {
  const int n = static_cast<int>(L.rows());
  const double* a = L.data();
  double* y = x.data();
  for (int j = 0; j < n; ++j) {  // L z = x, column by column
    const double* cj = a + static_cast<ptrdiff_t>(j) * n;
    y[j] /= cj[j];
    const double yj = y[j];
    for (int i = j + 1; i < n; ++i) y[i] -= cj[i] * yj;
  }
  for (int j = n - 1; j >= 0; --j) {  // Lᵀ x = z, a dot product down each column
    const double* cj = a + static_cast<ptrdiff_t>(j) * n;
    double sum = y[j];
    for (int i = j + 1; i < n; ++i) sum -= cj[i] * y[i];
    y[j] = sum / cj[j];
  }
}

}  // namespace

void System::build_pattern() {
  body_rows_.assign(static_cast<size_t>(nb()), {});
  for (size_t c = 0; c < constraints_.size(); ++c) {
    std::vector<int> bs = constraints_[c]->bodies();
    std::sort(bs.begin(), bs.end());
    bs.erase(std::unique(bs.begin(), bs.end()), bs.end());
    for (int b : bs) {
      if (b < 0 || b >= nb()) continue;
      for (int r = 0; r < constraints_[c]->rows(); ++r) body_rows_[static_cast<size_t>(b)].push_back(rows_[c] + r);
    }
  }
  for (auto& rows : body_rows_) std::sort(rows.begin(), rows.end());
  // the entries of M⁻¹ Dᵀ outside these blocks stay zero: written once here
  minv_Dt_.setZero(nv(), nc_);
  pattern_nc_ = nc_;
}

SolveStatus System::accelerations(const State& s, Eigen::VectorXd& vdot, Eigen::VectorXd& lambda) {
  assemble(s, phi_, D_, gamma_);
  applied_forces(s, g_);
  const int n = nv();
  v_.resize(n);
  for (int k = 0; k < nb(); ++k) {
    v_.segment<3>(6 * k) = s[k].rd;
    v_.segment<3>(6 * k + 3) = s[k].w;
  }
  // M⁻¹ block by block: (1/m) I and J⁻¹ = A J'⁻¹ Aᵀ
  const bool sparse = sparse_schur() && nc_ > 0;
  minv_g_.resize(n);
  inv_mass_.resize(static_cast<size_t>(nb()));
  Jinv_.resize(static_cast<size_t>(nb()));
  for (int k = 0; k < nb(); ++k) {
    const Body& b = bodies_[static_cast<size_t>(k)];
    const Mat3& A = s[k].A;
    const Mat3 Jinv = A * b.inertia.cwiseInverse().asDiagonal() * A.transpose();
    inv_mass_[static_cast<size_t>(k)] = 1.0 / b.mass;
    Jinv_[static_cast<size_t>(k)] = Jinv;
    minv_g_.segment<3>(6 * k) = g_.segment<3>(6 * k) / b.mass;
    minv_g_.segment<3>(6 * k + 3) = Jinv * g_.segment<3>(6 * k + 3);
  }
  if (nc_ == 0) {  // free bodies: no multipliers, and no pivots to compare
    last_rcond_ = 1.0;
    last_rank_ = 0;
    lambda.resize(0);
    vdot = minv_g_;
    return SolveStatus::kOk;
  }
  if (sparse) {
    if (!schur_.built()) {
      std::vector<int> counts;
      std::vector<std::vector<int>> joined;
      for (const auto& c : constraints_) {
        counts.push_back(c->rows());
        joined.push_back(c->bodies());
      }
      schur_.build(rows_, counts, joined, nb());
    }
    schur_.multiply_D(D_, minv_g_, Dx_);
    schur_.multiply_D(D_, v_, Dv_);
    stabilized_rhs(s, Dx_, Dv_);
    return accelerations_sparse(vdot, lambda);
  }
  // the dense path, body by body: a body's six columns of D are non-zero only in the rows of the
  // equations that join it (body_rows_), so W = M⁻¹ Dᵀ, D M⁻¹ g, D v and the lower triangle of
  // S = D W = Σ_k D_k M_k⁻¹ D_kᵀ are sums over those blocks (docs/equations.md, "Cost of an evaluation")
  if (pattern_nc_ != nc_) build_pattern();
  Dx_.setZero(nc_);
  Dv_.setZero(nc_);
  S_.setZero(nc_, nc_);
  const double* D = D_.data();
  const ptrdiff_t ld = nc_;  // D is column-major: D(i, c) = D[i + c ld]
  for (int k = 0; k < nb(); ++k) {
    const std::vector<int>& R = body_rows_[static_cast<size_t>(k)];
    if (R.empty()) continue;
    const double m = bodies_[static_cast<size_t>(k)].mass;
    const Mat3& Jinv = Jinv_[static_cast<size_t>(k)];
    const double* Dk = D + 6 * k * ld;  // column 6k
    const double* xg = minv_g_.data() + 6 * k;
    const double* xv = v_.data() + 6 * k;
    for (int i : R) {
      double* w = minv_Dt_.data() + static_cast<ptrdiff_t>(i) * n + 6 * k;  // W(6k.., i)
      double dr[6];
      for (int a = 0; a < 6; ++a) dr[a] = Dk[i + a * ld];
      for (int a = 0; a < 3; ++a) w[a] = dr[a] / m;
      for (int a = 0; a < 3; ++a) w[3 + a] = Jinv(a, 0) * dr[3] + Jinv(a, 1) * dr[4] + Jinv(a, 2) * dr[5];
      double sg = 0.0, sv = 0.0;
      for (int a = 0; a < 6; ++a) {
        sg += dr[a] * xg[a];
        sv += dr[a] * xv[a];
      }
      Dx_(i) += sg;
      Dv_(i) += sv;
    }
    // S(i, j) += D(i, 6k..) W(6k.., j) for j <= i
    for (size_t p = 0; p < R.size(); ++p) {
      const int i = R[p];
      double dr[6];
      for (int a = 0; a < 6; ++a) dr[a] = Dk[i + a * ld];
      double* Si = S_.data() + i;  // S(i, j) = Si[j ld]
      for (size_t q = 0; q <= p; ++q) {
        const int j = R[q];
        const double* w = minv_Dt_.data() + static_cast<ptrdiff_t>(j) * n + 6 * k;
        double sum = 0.0;
        for (int a = 0; a < 6; ++a) sum += dr[a] * w[a];
        Si[j * ld] += sum;
      }
    }
  }
  stabilized_rhs(s, Dx_, Dv_);
  // independent equations, the common case: Cholesky, accepted where its pivots (the squares of
  // L's diagonal) stay above rcond × the largest; otherwise the rank-revealing pivoted solve
  L_ = S_;
  double lmin = 0.0, lmax = 0.0;
  bool solved = false;
  if (cholesky_in_place(L_, lmin, lmax)) {
    const double ratio = lmin / lmax;
    if (ratio * ratio > rcond_min_) {
      last_rcond_ = ratio * ratio;
      last_rank_ = nc_;
      lambda = rhs_;
      cholesky_solve(L_, lambda);
      solved = true;
    }
  }
  if (!solved) {
    S_.triangularView<Eigen::StrictlyUpper>() = S_.transpose();  // the pivoted solve swaps whole rows and columns
    solve_multipliers(lambda);
  }
  if (!lambda.allFinite()) return SolveStatus::kSingular;
  // v̇ = M⁻¹ (g - Dᵀ λ) = M⁻¹ g - W λ, over the same blocks
  vdot = minv_g_;
  for (int k = 0; k < nb(); ++k)
    for (int i : body_rows_[static_cast<size_t>(k)]) {
      const double* w = minv_Dt_.data() + static_cast<ptrdiff_t>(i) * n + 6 * k;
      const double li = lambda(i);
      for (int a = 0; a < 6; ++a) vdot(6 * k + a) -= w[a] * li;
    }
  return SolveStatus::kOk;
}

void System::stabilized_rhs(const State& s, const Eigen::VectorXd& Dminv_g, const Eigen::VectorXd& Dv) {
  // right-hand side of the acceleration equations with Baumgarte stabilization:
  // D M⁻¹ g - γ + 2α Φ̇ + β² Φ, Φ̇ = D v (+ Φ_t for the drivers)
  rhs_ = Dminv_g;
  rhs_ -= gamma_;
  rhs_ += 2.0 * alpha_ * Dv;
  if (rheonomic_) {
    phi_t(s, phit_);
    rhs_ += 2.0 * alpha_ * phit_;
  }
  rhs_ += beta_ * beta_ * phi_;
}

SolveStatus System::accelerations_sparse(Eigen::VectorXd& vdot, Eigen::VectorXd& lambda) {
  vdot = minv_g_;
  if (schur_.factorize(D_, inv_mass_, Jinv_, rcond_min_)) {
    last_rcond_ = schur_.pivot_ratio();
    last_rank_ = nc_;
    schur_.solve(rhs_, lambda);
  } else {  // dependent equations: the dense rank-revealing solve of the same S
    schur_.dense_S(S_);
    solve_multipliers(lambda);
  }
  if (!lambda.allFinite()) return SolveStatus::kSingular;
  schur_.subtract_W_lambda(lambda, vdot);  // v̇ = M⁻¹ (g - Dᵀ λ)
  return SolveStatus::kOk;
}

void System::solve_multipliers(Eigen::VectorXd& lambda) {
  // Cholesky with diagonal pivoting on the updated Schur complement (LAPACK's dpstrf; Eigen's
  // LDLT pivots on the not yet updated diagonal and does not reveal the rank, README "Design
  // notes"): P S Pᵀ = L Lᵀ, each pivot the largest remaining diagonal, so the pivots fall and the
  // rank r is the number above rcond × the first. With L = [L11 0; L21 ·]:
  //   basic solution  μ_b = L11⁻ᵀ L11⁻¹ (P rhs)_1 on the first r rows, 0 on the others
  //   null space of S N = [-L11⁻ᵀ L21ᵀ; I]
  //   minimum norm    μ = μ_b - N (NᵀN)⁻¹ Nᵀ μ_b,  λ = Pᵀ μ
  // The accelerations M⁻¹ (g - Dᵀ λ) are the same for every solution (Dᵀ N = 0 up to rounding).
  const int n = nc_;
  perm_.resize(n);
  for (int i = 0; i < n; ++i) perm_[static_cast<size_t>(i)] = i;
  Eigen::MatrixXd& A = S_;
  double d0 = 0.0;
  int r = 0;
  for (; r < n; ++r) {
    int p = r;
    A.diagonal().tail(n - r).maxCoeff(&p);
    p += r;
    const double piv = A(p, p);
    if (r == 0) d0 = piv;
    if (!(piv > rcond_min_ * d0) || !(d0 > 0.0)) break;
    if (p != r) {
      A.row(r).swap(A.row(p));
      A.col(r).swap(A.col(p));
      std::swap(perm_[static_cast<size_t>(r)], perm_[static_cast<size_t>(p)]);
    }
    const double l = std::sqrt(piv);
    A(r, r) = l;
    const int m = n - r - 1;
    if (m == 0) continue;
    A.col(r).tail(m) /= l;
    A.bottomRightCorner(m, m).noalias() -= A.col(r).tail(m) * A.col(r).tail(m).transpose();
  }
  last_rank_ = r;
  last_rcond_ = r > 0 ? A(r - 1, r - 1) * A(r - 1, r - 1) / d0 : 0.0;
  mu_.resize(n);
  for (int i = 0; i < n; ++i) mu_(i) = rhs_(perm_[static_cast<size_t>(i)]);
  const int k = n - r;
  const auto L11 = A.topLeftCorner(r, r).triangularView<Eigen::Lower>();
  auto mu1 = mu_.head(r);
  L11.solveInPlace(mu1);
  L11.transpose().solveInPlace(mu1);
  if (k > 0) {
    mu_.tail(k).setZero();
    null_.resize(n, k);
    null_.topRows(r) = -A.bottomLeftCorner(k, r).transpose();
    if (r > 0) L11.transpose().solveInPlace(null_.topRows(r));
    null_.bottomRows(k).setIdentity();
    const Eigen::MatrixXd NtN = null_.transpose() * null_;
    mu_ -= null_ * NtN.llt().solve(null_.transpose() * mu_);
  }
  lambda.resize(n);
  for (int i = 0; i < n; ++i) lambda(perm_[static_cast<size_t>(i)]) = mu_(i);
}

void System::coordinate_rates(const double* q, const double* v, double* qdot) const {
  for (int k = 0; k < nb(); ++k) {
    for (int a = 0; a < 3; ++a) qdot[7 * k + a] = v[6 * k + a];
    const Vec4 p(q[7 * k + 3], q[7 * k + 4], q[7 * k + 5], q[7 * k + 6]);
    const Vec3 w(v[6 * k + 3], v[6 * k + 4], v[6 * k + 5]);
    const Vec4 pd = euler_rate(p, w) - k_euler_ * (p.squaredNorm() - 1.0) * p;
    for (int a = 0; a < 4; ++a) qdot[7 * k + 3 + a] = pd(a);
  }
}

double System::kinetic_energy(const State& s) const {
  double t = 0.0;
  for (int k = 0; k < nb(); ++k) {
    const Body& b = bodies_[static_cast<size_t>(k)];
    const Vec3 wl = s[k].A.transpose() * s[k].w;
    t += 0.5 * b.mass * s[k].rd.squaredNorm() + 0.5 * wl.dot(b.inertia.cwiseProduct(wl));
  }
  return t;
}

double System::potential_energy(const State& s) const {
  double u = 0.0;
  for (const auto& f : forces_)
    if (f->enabled && f->field()) u += f->potential_energy(s);
  return u;
}

double System::stored_energy(const State& s) const {
  double u = 0.0;
  for (const auto& f : forces_)
    if (f->enabled && !f->field()) u += f->potential_energy(s);
  return u;
}

double System::dissipated_power(const State& s) const {
  double p = 0.0;
  for (const auto& f : forces_)
    if (f->enabled) p += f->dissipated_power(s);
  return p;
}

}  // namespace talus::core
