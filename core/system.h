// A constrained multibody system in Cartesian coordinates with Euler parameters (docs/equations.md).
// The System hands each constraint its rows, assembles M, D, γ and g, and solves Eq. (1):
//   [M Dᵀ; D 0] (v̇, λ) = (g, γ - 2αΦ̇ - β²Φ)
// M is block diagonal (m_k I, J_k = A_k J'_k A_kᵀ), so the solve goes through the Schur complement
// S = D M⁻¹ Dᵀ, formed body by body over the equations that join each body (a constraint's rows of
// D vanish outside the columns of Constraint::bodies(); docs/equations.md, "Cost of an evaluation"):
// by Cholesky where its pivots stay well apart, otherwise by a Cholesky with
// diagonal pivoting that reveals its rank (docs/equations.md,
// "Redundant constraints"): equations whose pivots fall below the rank threshold are dependent on
// the others (redundant joints of a closed loop, or a singular position), the accelerations are
// those of the independent equations, and the multipliers are the minimum-norm ones.
#pragma once
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/body.h"
#include "core/constraint.h"
#include "core/force_element.h"
#include "core/sparse_schur.h"
#include "core/state.h"

namespace talus::core {

enum class SolveStatus { kOk, kSingular };

// how S = D M⁻¹ Dᵀ is formed and factorized: dense (Cholesky, the pivoted Cholesky where its
// pivots fall apart), sparse (core/sparse_schur.h, the dense pivoted Cholesky where its pivots fall
// apart), or automatic: sparse from kSparseMinRows constraint equations on, where it is faster
enum class SchurSolver { kAuto, kDense, kSparse };
constexpr int kSparseMinRows = 60;

class System {
 public:
  int add_body(Body b);  // returns its index
  void add_constraint(std::unique_ptr<Constraint> c);
  void add_force(std::unique_ptr<ForceElement> f);
  void set_baumgarte(double alpha, double beta) { alpha_ = alpha; beta_ = beta; }
  double baumgarte_alpha() const { return alpha_; }
  double baumgarte_beta() const { return beta_; }
  // Euler-parameter norm stabilization rate (1/s): ṗ += -k (pᵀp - 1) p; 0 disables it
  void set_euler_stabilization(double k) { k_euler_ = k; }
  double euler_stabilization() const { return k_euler_; }
  // a pivot of S below rcond × its largest pivot marks a dependent equation
  void set_singularity_threshold(double rcond) { rcond_min_ = rcond; }
  double singularity_threshold() const { return rcond_min_; }
  void set_schur_solver(SchurSolver s) { schur_mode_ = s; }
  // whether accelerations() forms S by its sparsity (the mode, and for kAuto the size)
  bool sparse_schur() const {
    return schur_mode_ == SchurSolver::kSparse || (schur_mode_ == SchurSolver::kAuto && nc_ >= kSparseMinRows);
  }

  int nb() const { return static_cast<int>(bodies_.size()); }
  int nq() const { return 7 * nb(); }
  int nv() const { return 6 * nb(); }
  int nc() const { return nc_; }
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<std::unique_ptr<Constraint>>& constraints() const { return constraints_; }
  const std::vector<std::unique_ptr<ForceElement>>& forces() const { return forces_; }
  int row_of(size_t constraint) const { return rows_[constraint]; }

  // initial coordinates from the bodies (q: 7 nb, v: 6 nb)
  void initial_coordinates(Eigen::VectorXd& q, Eigen::VectorXd& v) const;
  // replaces the bodies' initial coordinates (after an assembly); the joints keep their geometry
  void set_initial_coordinates(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  // assembled quantities at a state (Φ: nc, D: nc x nv, γ: nc, g: nv)
  void assemble(const State& s, Eigen::VectorXd& phi, Eigen::MatrixXd& D, Eigen::VectorXd& gamma) const;
  void applied_forces(const State& s, Eigen::VectorXd& g) const;  // g of Eq. 1 incl. -ω̃Jω
  // ∂Φ/∂t (nc): zero but for the drivers' rows; Φ̇ = D v + Φ_t
  void phi_t(const State& s, Eigen::VectorXd& out) const;
  bool rheonomic() const { return rheonomic_; }

  // Eq. (1): v̇ (nv) and λ (nc, the minimum-norm multipliers where they are not unique); the ratio
  // of the smallest kept pivot of S to its largest is in last_rcond(), the rank of S in last_rank();
  // kSingular only when the result is not finite
  SolveStatus accelerations(const State& s, Eigen::VectorXd& vdot, Eigen::VectorXd& lambda);
  double last_rcond() const { return last_rcond_; }
  int last_rank() const { return last_rank_; }
  const Eigen::VectorXd& last_phi() const { return phi_; }  // Φ of the last accelerations() or update_phi() call
  // Φ of every constraint at s into last_phi() (the joint-coordinate formulation's check of its joints)
  void update_phi(const State& s);

  // q̇ (7 nb) from v: ṙ and the Euler-parameter rates, with the norm stabilization
  void coordinate_rates(const double* q, const double* v, double* qdot) const;

  double kinetic_energy(const State& s) const;
  double potential_energy(const State& s) const;  // Σ enabled field elements' energy (gravity)
  double stored_energy(const State& s) const;     // Σ enabled elastic elements' energy (cone, springs)
  double dissipated_power(const State& s) const;  // Σ enabled force elements' power (≤ 0)

  // the dissipated work of each dissipative element is integrated as a state of its own: nw()
  // slots after (q, v), at least one (kept at zero when no element dissipates)
  int nw() const { return std::max<int>(1, static_cast<int>(work_slot_.size())); }
  // the work slot of force element f, or -1 when it does not dissipate
  int work_slot(size_t f) const;
  // power of each work slot (nw)
  void dissipated_powers(const State& s, double* out) const;

 private:
  void solve_multipliers(Eigen::VectorXd& lambda);  // S λ = rhs_ by pivoted Cholesky, minimum norm
  SolveStatus accelerations_sparse(Eigen::VectorXd& vdot, Eigen::VectorXd& lambda);
  void stabilized_rhs(const State& s, const Eigen::VectorXd& Dminv_g, const Eigen::VectorXd& Dv);
  void build_pattern();  // body_rows_ from the constraints' bodies
  std::vector<Body> bodies_;
  std::vector<std::unique_ptr<Constraint>> constraints_;
  std::vector<std::unique_ptr<ForceElement>> forces_;
  std::vector<int> rows_;  // first row of each constraint
  std::vector<size_t> work_slot_;  // the force element of each work slot
  int nc_ = 0;
  bool rheonomic_ = false;
  double alpha_ = 5.0, beta_ = 5.0, k_euler_ = 100.0, rcond_min_ = 1e-12;
  double last_rcond_ = 1.0;
  int last_rank_ = 0;
  // scratch (one System per case; not shared between threads)
  Eigen::VectorXd phi_, gamma_, g_, rhs_, minv_g_, v_, phit_;
  Eigen::MatrixXd D_, minv_Dt_, S_, L_, null_;
  Eigen::VectorXd mu_;
  std::vector<int> perm_;
  // the rows of D with non-zero entries in each body's columns (ascending), for nc_ equations
  std::vector<std::vector<int>> body_rows_;
  int pattern_nc_ = -1;
  SchurSolver schur_mode_ = SchurSolver::kAuto;
  SparseSchur schur_;
  std::vector<double> inv_mass_;
  std::vector<Mat3> Jinv_;
  Eigen::VectorXd Dx_, Dv_;
};

}  // namespace talus::core
