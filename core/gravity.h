// Uniform gravity: f_k = m_k g on every body; potential -Σ m_k g·r_k.
#pragma once
#include <vector>

#include "core/force_element.h"

namespace talus::core {

class Gravity final : public ForceElement {
 public:
  Gravity(const Vec3& g, std::vector<double> masses) : g_(g), m_(std::move(masses)) {}
  std::string_view type() const override { return "gravity"; }
  void add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const override;
  double potential_energy(const State& s) const override;
  bool field() const override { return true; }
  std::vector<int> bodies() const override;
  std::vector<std::string> output_names() const override { return {"potential_J"}; }
  void outputs(const State& s, double work, double* out) const override;

 private:
  Vec3 g_;
  std::vector<double> m_;  // (nb)
};

}  // namespace talus::core
