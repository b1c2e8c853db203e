// Joint damper (docs/equations.md, "Joint damper", Eq. 34): m^d = -j_h (ω_moving - ω_reference) on the moving body and
// -m^d on the reference body. Its power -j_h |ω_rel|² is never positive.
#pragma once
#include "core/force_element.h"

namespace talus::core {

class JointDamper final : public ForceElement {
 public:
  JointDamper(int moving, int reference, double coefficient) : mov_(moving), ref_(reference), c_(coefficient) {}
  std::string_view type() const override { return "joint_damper"; }
  void add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  double dissipated_power(const State& s) const override;
  bool dissipative() const override { return true; }
  std::vector<int> bodies() const override { return {mov_, ref_}; }
  std::vector<std::string> output_names() const override { return {"moment_N_m", "power_W", "work_J"}; }
  void outputs(const State& s, double work, double* out) const override;
  Vec3 moment(const State& s) const;  // m^d on the moving body

 private:
  int mov_, ref_;
  double c_;  // j_h, N·m·s
};

}  // namespace talus::core
