// Initial conditions that hold (README "Initial conditions"): a Newton least-squares assembly of
// the positions, Φ(q) = 0, and the projection of the velocities onto D v = 0. Each correction is
// the smallest in the mass-weighted norm ‖δ‖²_M = Σ m_k |δr_k|² + δθ_kᵀ J_k δθ_k:
//   δ = -M⁻¹ Dᵀ (D M⁻¹ Dᵀ)⁺ Φ        (positions, one Newton step; δθ a rotation vector)
//   v ← v - M⁻¹ Dᵀ (D M⁻¹ Dᵀ)⁺ D v   (velocities, exact in one step)
// The pseudo-inverse (complete orthogonal decomposition) accepts redundant constraints.
// Joint angles and rates that the model gives are held (HeldRotation): their equations join Φ in
// the assembly and D in the projection, so that in a closed loop the other joints follow the given
// ones instead of the smallest change undoing them (docs/equations.md, "Initial conditions").
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "core/system.h"

namespace talus::core {

// A joint's relative rotation, held about some of its axes: ω_i - ω_j = Σ_m w_m a_m, each axis a_m
// fixed in the body carrier[m] (a revolute joint: its axis; a universal joint: s_i in body i, s_j in
// body j). A held angle keeps the component of the relative rotation along a_m (in the dual basis
// of the axes) at its value where the assembly starts; a held rate sets w_m.
struct HeldRotation {
  std::string joint;  // its name, for messages
  int body_i = -1, body_j = -1;
  std::vector<Vec3> axes_local;  // a_m in the frame of carrier[m]
  std::vector<int> carrier;
  std::vector<int> held_angles;                  // indices m
  std::vector<std::pair<int, double>> held_rates;  // (m, w_m in rad/s)
};

struct AssemblyResult {
  bool converged = false;
  int iterations = 0;
  double phi_before = 0.0, phi_after = 0.0;  // ‖Φ‖
  double held_after = 0.0;                   // rad: how far the held angles are from their values
  std::vector<double> moved_m, turned_rad;   // per body: |Δr|, rotation angle of the correction
};

// moves q (7 nb) until ‖Φ‖ ≤ tol and the held angles are within 1e-11 rad of their values at the
// start, or max_iterations Newton steps; q's Euler parameters stay unit
AssemblyResult assemble_positions(const System& sys, Eigen::VectorXd& q, double tol, int max_iterations = 50,
                                  const std::vector<HeldRotation>& held = {});

struct ProjectionResult {
  double dv_before = 0.0, dv_after = 0.0;     // ‖D v + Φ_t‖
  double held_before = 0.0, held_after = 0.0;  // rad/s: ‖w - w_given‖ over the held rates
  std::vector<double> dvel_m_s, domega_rad_s;  // per body: |Δṙ|, |Δω|
};

// projects v (6 nb) onto D(q) v + Φ_t = 0 (t = 0) and the held rates with the smallest change in
// the mass-weighted norm; where the held rates ask for a motion the joints do not allow, the
// result is the least-squares compromise and dv_after or held_after says so
ProjectionResult project_velocities(const System& sys, const Eigen::VectorXd& q, Eigen::VectorXd& v,
                                    const std::vector<HeldRotation>& held = {});

// the relative rates w_m of a held joint at (q, v), every axis of it
Eigen::VectorXd held_rates(const HeldRotation& h, const Eigen::VectorXd& q, const Eigen::VectorXd& v);

// the inverse mass matrix M⁻¹ (6 nb, block diagonal) at positions q
Eigen::MatrixXd inverse_mass(const System& sys, const Eigen::VectorXd& q);

// The rank of the constraint equations at positions q (docs/equations.md, "Redundant
// constraints"): the eigenvalues of S = D M⁻¹ Dᵀ above threshold × the largest count; the
// eigenvectors of the others span the left null space of D (the combinations of equations that
// vanish identically), and the constraints with rows in it are the ones involved in a redundancy.
struct ConstraintRank {
  int equations = 0;                // nc
  int rank = 0;                     // rank of D
  int degrees_of_freedom = 0;       // nv - rank
  std::vector<size_t> redundant;    // constraints (indices) whose rows take part in a redundancy
};
ConstraintRank constraint_rank(const System& sys, const Eigen::VectorXd& q, double threshold);

}  // namespace talus::core
