// Point-to-point spring-damper-actuator (docs/equations.md, "Force elements"): a force f along the
// line from P_i (body i) to P_j (body j), tension positive, length L = |P_j - P_i|, rate L̇.
//   linear:   f = k (L - L0) + c L̇ + f_a
//   table:    f = T(L - L0) + c L̇ + f_a, T piecewise linear through (stretch, force) knots,
//             extended by its end segments
//   ligament: Blankevoort & Huiskes (1991), strain ε = (L - L0)/L0, toe strain ε_t:
//             f_e = 0 (ε < 0), k ε²/(2 ε_t) (0 ≤ ε ≤ ε_t), k (ε - ε_t/2) (ε > ε_t)
//             (their ε_l is ε_t/2); damping only in tension: f = max(0, f_e + c L̇) for ε > 0
// The elastic part stores U = ∫ f_e dL; the rest of the force's power (damping, actuator) is the
// element's work.
#pragma once
#include <vector>

#include "core/constraint.h"
#include "core/force_element.h"

namespace talus::core {

class SpringDamper final : public ForceElement {
 public:
  enum class Law { kLinear, kTable, kLigament };
  struct Params {
    Law law = Law::kLinear;
    double rest_length = 0.0;   // L0
    double stiffness = 0.0;     // k: N/m (linear), N per unit strain (ligament)
    double damping = 0.0;       // c, N·s/m
    double actuator = 0.0;      // f_a, N (tension positive)
    double toe_strain = 0.03;   // ε_t (ligament)
    std::vector<double> stretch, force;  // the table's knots (table), stretch increasing
  };
  SpringDamper(int i, const Body& bi, int j, const Body& bj, const Vec3& Pi, const Vec3& Pj, Params p);
  std::string_view type() const override { return "spring_damper"; }
  void add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  double potential_energy(const State& s) const override;
  double dissipated_power(const State& s) const override;
  bool dissipative() const override { return p_.damping != 0.0 || p_.actuator != 0.0; }
  std::vector<int> bodies() const override { return {i_, j_}; }
  std::vector<Constraint::Attachment> attachments() const override;
  std::vector<std::string> output_names() const override {
    return {"length_m", "stretch_m", "force_N", "power_W", "stored_J", "work_J"};
  }
  void outputs(const State& s, double work, double* out) const override;

  const Params& params() const { return p_; }
  // the law as a function of the length and its rate: elastic force, total force, stored energy
  double elastic_force(double L) const;
  double force(double L, double Ld) const;
  double energy(double L) const;

 private:
  int i_, j_;
  Vec3 sPi_, sPj_;
  Params p_;
  std::vector<double> table_energy_;  // ∫ T from the first knot to each knot
  double table_antiderivative(double x) const;
  void geometry(const State& s, Vec3& e, double& L, double& Ld, Vec3& Si, Vec3& Sj) const;
};

}  // namespace talus::core
