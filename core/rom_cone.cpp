#include "core/rom_cone.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace talus::core {

RomCone::RomCone(int moving, int reference, const Vec3& u_xi, const Vec3& u_eta, const Vec3& u_r,
                 std::vector<ConeKnot> knots, double delta_sigma, double max_moment, bool active)
    : mov_(moving), ref_(reference), u_xi_(u_xi), u_eta_(u_eta), u_zeta_(u_xi.cross(u_eta)), u_r_(u_r),
      knots_(std::move(knots)), dsigma_(delta_sigma), mp_(max_moment) {
  enabled = active;
  if (knots_.empty()) throw std::invalid_argument("rom_cone needs at least one knot");
  std::sort(knots_.begin(), knots_.end(), [](const ConeKnot& a, const ConeKnot& b) { return a.longitude < b.longitude; });
}

double RomCone::sigma_max(double psi) const {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const size_t n = knots_.size();
  if (n == 1) return knots_[0].sigma_max;
  psi = std::fmod(psi, two_pi);
  if (psi < 0.0) psi += two_pi;
  // the segment [k, k+1] containing psi; the last segment wraps from the last knot to the first + 2π
  size_t k = n - 1;
  for (size_t i = 0; i + 1 < n; ++i)
    if (psi >= knots_[i].longitude && psi < knots_[i + 1].longitude) { k = i; break; }
  const ConeKnot& a = knots_[k];
  const ConeKnot& b = knots_[(k + 1) % n];
  double la = a.longitude, lb = b.longitude;
  if (k == n - 1) {
    lb += two_pi;
    if (psi < la) psi += two_pi;
  }
  const double w = (psi - la) / (lb - la);
  return a.sigma_max + w * (b.sigma_max - a.sigma_max);
}

double RomCone::magnitude(double kappa) const {
  if (kappa <= 0.0) return 0.0;
  const double r = kappa / dsigma_;
  if (r > 1.0) return mp_;
  return mp_ * r * r * (3.0 - 2.0 * r);
}

double RomCone::stored_energy(double kappa) const {
  if (kappa <= 0.0) return 0.0;
  // ∫₀^min(κ,Δσ) m_p(3r²-2r³) cos k dk by 8-point Gauss-Legendre (a polynomial times cos: exact to
  // rounding for these spans), plus m_p (sin κ - sin Δσ) beyond Δσ
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double b = std::min(kappa, dsigma_);
  double sum = 0.0;
  for (int i = 0; i < 4; ++i)
    for (double sgn : {-1.0, 1.0}) {
      const double k = 0.5 * b * (1.0 + sgn * x[i]);
      sum += w[i] * magnitude(k) * std::cos(k);
    }
  double u = 0.5 * b * sum;
  if (kappa > dsigma_) u += mp_ * (std::sin(kappa) - std::sin(dsigma_));
  return u;
}

ConeAngles RomCone::angles(const State& s) const {
  ConeAngles c;
  const Mat3& Ar = s[ref_].A;
  c.u_xi = Ar * u_xi_;
  c.u_eta = Ar * u_eta_;
  c.u_zeta = Ar * u_zeta_;
  c.u_r = s[mov_].A * u_r_;
  const double x = c.u_r.dot(c.u_xi), y = c.u_r.dot(c.u_eta), z = c.u_r.dot(c.u_zeta);
  c.psi = std::atan2(y, x);  // Eq. 36
  if (c.psi < 0.0) c.psi += 2.0 * std::numbers::pi;
  c.sigma = std::atan2(std::hypot(x, y), z);  // Eq. 37, well conditioned near σ = 0
  c.sigma_max = sigma_max(c.psi);
  c.kappa = c.sigma - c.sigma_max;
  return c;
}

Vec3 RomCone::moment(const State& s) const {
  if (!enabled) return Vec3::Zero();
  const ConeAngles c = angles(s);
  const double f = magnitude(c.kappa);
  if (f == 0.0) return Vec3::Zero();
  const double cs = std::cos(c.sigma_max), ss = std::sin(c.sigma_max);
  const Vec3 n = -(cs * std::cos(c.psi) * c.u_xi + cs * std::sin(c.psi) * c.u_eta - ss * c.u_zeta);
  return f * c.u_r.cross(n);  // Eq. 38
}

void RomCone::add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const {
  if (!enabled) return;
  const Vec3 m = moment(s);
  g.segment<3>(6 * mov_ + 3) += m;
  g.segment<3>(6 * ref_ + 3) -= m;
}

double RomCone::potential_energy(const State& s) const {
  if (!enabled) return 0.0;
  return stored_energy(angles(s).kappa);
}

void RomCone::outputs(const State& s, double, double* out) const {
  constexpr double deg = 180.0 / std::numbers::pi;
  const ConeAngles c = angles(s);
  out[0] = c.sigma * deg;
  out[1] = c.psi * deg;
  out[2] = c.sigma_max * deg;
  out[3] = c.kappa * deg;
  out[4] = moment(s).norm();
  out[5] = enabled ? stored_energy(c.kappa) : 0.0;
}

}  // namespace talus::core
