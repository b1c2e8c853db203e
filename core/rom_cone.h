// Range-of-motion circumduction cone (docs/equations.md, "Range-of-motion cone"; the paper's Sect. 4, Eqs. 33-38).
// Joint frame u_ξ, u_η, u_ζ = u_ξ × u_η fixed in the reference body; u_r fixed in the moving body.
//   longitude ψ = atan2(u_r·u_η, u_r·u_ξ) in [0, 2π), latitude σ = angle(u_r, u_ζ)
//   σ_max(ψ): periodic piecewise-linear through knots; κ = σ - σ_max, r = κ/Δσ
//   |m^mr| = 0 (κ ≤ 0), m_p (3r² - 2r³) (0 < r ≤ 1), m_p (r > 1)   — C¹ at κ = 0 and κ = Δσ
//   m^mr = |m^mr| u_r × n with n = -(cos σ_max cos ψ u_ξ + cos σ_max sin ψ u_η - sin σ_max u_ζ)
// applied on the moving body, -m^mr on the reference body. Its power on the moving body is
// -|m^mr| cos κ σ̇, so where σ_max does not depend on ψ the moment derives from the potential
// U(κ) = ∫₀^κ |m^mr|(k) cos k dk, which potential_energy() returns.
#pragma once
#include <vector>

#include "core/force_element.h"

namespace talus::core {

struct ConeKnot {
  double longitude;  // rad, in [0, 2π)
  double sigma_max;  // rad
};

struct ConeAngles {
  double psi = 0.0, sigma = 0.0, sigma_max = 0.0, kappa = 0.0;
  Vec3 u_r, u_xi, u_eta, u_zeta;
};

class RomCone final : public ForceElement {
 public:
  // u_xi, u_eta in the reference body's coordinates (orthonormal), u_r in the moving body's
  RomCone(int moving, int reference, const Vec3& u_xi, const Vec3& u_eta, const Vec3& u_r,
          std::vector<ConeKnot> knots, double delta_sigma, double max_moment, bool active);
  std::string_view type() const override { return "rom_cone"; }
  void add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  double potential_energy(const State& s) const override;
  std::vector<int> bodies() const override { return {mov_, ref_}; }
  // ψ, σ, σ_max, κ (also when disabled), |m^mr| and U
  std::vector<std::string> output_names() const override {
    return {"latitude_deg", "longitude_deg", "sigma_max_deg", "kappa_deg", "moment_N_m", "stored_J"};
  }
  void outputs(const State& s, double work, double* out) const override;

  ConeAngles angles(const State& s) const;
  double sigma_max(double psi) const;       // periodic piecewise-linear interpolation
  double magnitude(double kappa) const;     // |m^mr|(κ)
  double stored_energy(double kappa) const; // U(κ)
  Vec3 moment(const State& s) const;        // m^mr on the moving body
  bool active() const { return enabled; }

 private:
  int mov_, ref_;
  Vec3 u_xi_, u_eta_, u_zeta_, u_r_;
  std::vector<ConeKnot> knots_;  // sorted by longitude
  double dsigma_, mp_;  // an inactive cone (enabled = false) still measures ψ and σ but applies nothing
};

}  // namespace talus::core
