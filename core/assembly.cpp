#include "core/assembly.h"

#include <algorithm>
#include <cmath>

namespace talus::core {

namespace {

void constraint_rows(const System& sys, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& phi,
                     Eigen::MatrixXd& D) {
  State s;
  make_state(sys.nb(), q.data(), v.data(), 0.0, s);
  Eigen::VectorXd gamma;
  sys.assemble(s, phi, D, gamma);
}

// δ = -M⁻¹ Dᵀ (D M⁻¹ Dᵀ)⁺ r
Eigen::VectorXd min_norm_correction(const Eigen::MatrixXd& Minv, const Eigen::MatrixXd& D, const Eigen::VectorXd& r) {
  const Eigen::MatrixXd MDt = Minv * D.transpose();
  const Eigen::MatrixXd S = D * MDt;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(S);
  cod.setThreshold(1e-12);
  return -MDt * cod.solve(r);
}

// the joint's axes, global at q (columns), and their dual rows: P = S⁺, so that w = P (ω_i - ω_j)
Eigen::Matrix<double, 3, Eigen::Dynamic> axes_at(const HeldRotation& h, const Eigen::VectorXd& q) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> S(3, static_cast<Eigen::Index>(h.axes_local.size()));
  for (size_t m = 0; m < h.axes_local.size(); ++m)
    S.col(static_cast<Eigen::Index>(m)) = rotation_from_euler(q.segment<4>(7 * h.carrier[m] + 3)) * h.axes_local[m];
  return S;
}
Eigen::Matrix<double, Eigen::Dynamic, 3> dual_rows(const Eigen::Matrix<double, 3, Eigen::Dynamic>& S) {
  return S.completeOrthogonalDecomposition().pseudoInverse();
}

// J_l⁻¹(ρ), the inverse left Jacobian of SO(3): log(exp(φ) exp(ρ)) = ρ + J_l⁻¹(ρ) φ + O(φ²)
Mat3 inverse_left_jacobian(const Vec3& rho) {
  const double th = rho.norm();
  const Mat3 K = skew(rho);
  const double c = th < 1e-4 ? 1.0 / 12.0 + th * th / 720.0 : 1.0 / (th * th) - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th));
  return Mat3::Identity() - 0.5 * K + c * K * K;
}

// the held angles' residuals h (the relative rotation since q0 along the held axes, dual basis at
// q0) and their rows H on the rotation vectors δθ of bodies i and j (docs/equations.md)
void held_angle_rows(const std::vector<HeldRotation>& held, const Eigen::VectorXd& q0, const Eigen::VectorXd& q,
                     int nv, Eigen::VectorXd& h, Eigen::MatrixXd& H) {
  int rows = 0;
  for (const HeldRotation& hr : held) rows += static_cast<int>(hr.held_angles.size());
  h.setZero(rows);
  H.setZero(rows, nv);
  int r = 0;
  for (const HeldRotation& hr : held) {
    if (hr.held_angles.empty()) continue;
    const auto P0 = dual_rows(axes_at(hr, q0));
    const auto rot = [&](const Eigen::VectorXd& x, int b) { return rotation_from_euler(x.segment<4>(7 * b + 3)); };
    const Mat3 dRi = rot(q, hr.body_i) * rot(q0, hr.body_i).transpose();
    const Mat3 dRj = rot(q, hr.body_j) * rot(q0, hr.body_j).transpose();
    const Eigen::AngleAxisd E(dRj.transpose() * dRi);
    const Vec3 rho = E.angle() * E.axis();
    const Mat3 Jrow = inverse_left_jacobian(rho) * dRj.transpose();
    for (int m : hr.held_angles) {
      h(r) = P0.row(m).dot(rho);
      const Eigen::RowVector3d row = P0.row(m) * Jrow;
      H.block<1, 3>(r, 6 * hr.body_i + 3) += row;
      H.block<1, 3>(r, 6 * hr.body_j + 3) -= row;
      ++r;
    }
  }
}

// the held rates' rows G on v and their values g
void held_rate_rows(const std::vector<HeldRotation>& held, const Eigen::VectorXd& q, int nv, Eigen::VectorXd& g,
                    Eigen::MatrixXd& G) {
  int rows = 0;
  for (const HeldRotation& hr : held) rows += static_cast<int>(hr.held_rates.size());
  g.setZero(rows);
  G.setZero(rows, nv);
  int r = 0;
  for (const HeldRotation& hr : held) {
    if (hr.held_rates.empty()) continue;
    const auto P = dual_rows(axes_at(hr, q));
    for (const auto& [m, w] : hr.held_rates) {
      G.block<1, 3>(r, 6 * hr.body_i + 3) += P.row(m);
      G.block<1, 3>(r, 6 * hr.body_j + 3) -= P.row(m);
      g(r) = w;
      ++r;
    }
  }
}

Eigen::MatrixXd stack(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd s(a.rows() + b.rows(), std::max(a.cols(), b.cols()));
  if (a.rows()) s.topRows(a.rows()) = a;
  if (b.rows()) s.bottomRows(b.rows()) = b;
  return s;
}
Eigen::VectorXd stack(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd s(a.size() + b.size());
  s << a, b;
  return s;
}

}  // namespace

Eigen::VectorXd held_rates(const HeldRotation& h, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const Vec3 rel = v.segment<3>(6 * h.body_i + 3) - v.segment<3>(6 * h.body_j + 3);
  return dual_rows(axes_at(h, q)) * rel;
}

Eigen::MatrixXd inverse_mass(const System& sys, const Eigen::VectorXd& q) {
  const int nb = sys.nb();
  Eigen::MatrixXd Minv = Eigen::MatrixXd::Zero(6 * nb, 6 * nb);
  for (int k = 0; k < nb; ++k) {
    const Body& b = sys.bodies()[static_cast<size_t>(k)];
    const Mat3 A = rotation_from_euler(q.segment<4>(7 * k + 3));
    Minv.block<3, 3>(6 * k, 6 * k) = Mat3::Identity() / b.mass;
    Minv.block<3, 3>(6 * k + 3, 6 * k + 3) = A * b.inertia.cwiseInverse().asDiagonal() * A.transpose();
  }
  return Minv;
}

AssemblyResult assemble_positions(const System& sys, Eigen::VectorXd& q, double tol, int max_iterations,
                                  const std::vector<HeldRotation>& held) {
  constexpr double kAngleTol = 1e-11;  // rad
  AssemblyResult res;
  const int nb = sys.nb();
  const Eigen::VectorXd q0 = q;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(sys.nv());  // the positions at t = 0
  Eigen::VectorXd phi, h;
  Eigen::MatrixXd D, H;
  constraint_rows(sys, q, v, phi, D);
  held_angle_rows(held, q0, q, sys.nv(), h, H);
  res.phi_before = res.phi_after = phi.size() ? phi.norm() : 0.0;
  while ((res.phi_after > tol || res.held_after > kAngleTol) && res.iterations < max_iterations) {
    const Eigen::VectorXd d = min_norm_correction(inverse_mass(sys, q), stack(D, H), stack(phi, h));
    for (int k = 0; k < nb; ++k) {
      q.segment<3>(7 * k) += d.segment<3>(6 * k);
      const Vec3 th = d.segment<3>(6 * k + 3);
      const double a = th.norm();
      if (a > 0.0) {
        const Eigen::AngleAxisd turn(a, th / a);
        const Vec4 p_old = q.segment<4>(7 * k + 3);
        Vec4 p = euler_from_rotation(turn.toRotationMatrix() * rotation_from_euler(p_old));
        if (p.dot(p_old) < 0.0) p = -p;
        q.segment<4>(7 * k + 3) = p;
      }
    }
    ++res.iterations;
    constraint_rows(sys, q, v, phi, D);
    held_angle_rows(held, q0, q, sys.nv(), h, H);
    res.phi_after = phi.norm();
    res.held_after = h.size() ? h.norm() : 0.0;
  }
  res.converged = res.phi_after <= tol && res.held_after <= kAngleTol;
  for (int k = 0; k < nb; ++k) {
    res.moved_m.push_back((q.segment<3>(7 * k) - q0.segment<3>(7 * k)).norm());
    const Mat3 R = rotation_from_euler(q.segment<4>(7 * k + 3)) * rotation_from_euler(q0.segment<4>(7 * k + 3)).transpose();
    res.turned_rad.push_back(Eigen::AngleAxisd(R).angle());
  }
  return res;
}

ProjectionResult project_velocities(const System& sys, const Eigen::VectorXd& q, Eigen::VectorXd& v,
                                    const std::vector<HeldRotation>& held) {
  ProjectionResult res;
  Eigen::VectorXd phi, g;
  Eigen::MatrixXd D, G;
  constraint_rows(sys, q, v, phi, D);
  held_rate_rows(held, q, sys.nv(), g, G);
  const Eigen::VectorXd v0 = v;
  if (D.rows() + G.rows() > 0) {
    // Φ̇ = D v + Φ_t at t = 0 (Φ_t: the drivers' rows); the held rates G v = g
    State s;
    make_state(sys.nb(), q.data(), v.data(), 0.0, s);
    Eigen::VectorXd phit = Eigen::VectorXd::Zero(D.rows());
    if (D.rows()) sys.phi_t(s, phit);
    const Eigen::VectorXd Dv = D * v + phit, Gv = G * v - g;
    res.dv_before = Dv.size() ? Dv.norm() : 0.0;
    res.held_before = Gv.size() ? Gv.norm() : 0.0;
    v += min_norm_correction(inverse_mass(sys, q), stack(D, G), stack(Dv, Gv));
    res.dv_after = D.rows() ? (D * v + phit).norm() : 0.0;
    res.held_after = G.rows() ? (G * v - g).norm() : 0.0;
  }
  for (int k = 0; k < sys.nb(); ++k) {
    res.dvel_m_s.push_back((v.segment<3>(6 * k) - v0.segment<3>(6 * k)).norm());
    res.domega_rad_s.push_back((v.segment<3>(6 * k + 3) - v0.segment<3>(6 * k + 3)).norm());
  }
  return res;
}

ConstraintRank constraint_rank(const System& sys, const Eigen::VectorXd& q, double threshold) {
  ConstraintRank res;
  res.equations = sys.nc();
  res.degrees_of_freedom = sys.nv();
  if (sys.nc() == 0) return res;
  Eigen::VectorXd phi;
  Eigen::MatrixXd D;
  constraint_rows(sys, q, Eigen::VectorXd::Zero(sys.nv()), phi, D);
  const Eigen::MatrixXd S = D * inverse_mass(sys, q) * D.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);  // eigenvalues in increasing order
  const Eigen::VectorXd& ev = eig.eigenvalues();
  const double top = std::max(ev(ev.size() - 1), 0.0);
  int null = 0;
  while (null < ev.size() && !(ev(null) > threshold * top)) ++null;
  res.rank = sys.nc() - null;
  res.degrees_of_freedom = sys.nv() - res.rank;
  if (null == 0) return res;
  // a row is involved where the (orthonormal) null basis has a row of non-negligible size
  const Eigen::MatrixXd N = eig.eigenvectors().leftCols(null);
  for (size_t c = 0; c < sys.constraints().size(); ++c) {
    const int r0 = sys.row_of(c), m = sys.constraints()[c]->rows();
    if (N.middleRows(r0, m).norm() > 1e-8) res.redundant.push_back(c);
  }
  return res;
}

}  // namespace talus::core
