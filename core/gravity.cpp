#include "core/gravity.h"

namespace talus::core {

void Gravity::add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const {
  for (size_t k = 0; k < s.bodies.size(); ++k) g.segment<3>(6 * static_cast<int>(k)) += m_[k] * g_;
}

double Gravity::potential_energy(const State& s) const {
  double v = 0.0;
  for (size_t k = 0; k < s.bodies.size(); ++k) v -= m_[k] * g_.dot(s.bodies[k].r);
  return v;
}

std::vector<int> Gravity::bodies() const {
  std::vector<int> b(m_.size());
  for (size_t k = 0; k < b.size(); ++k) b[k] = static_cast<int>(k);
  return b;
}

void Gravity::outputs(const State& s, double, double* out) const { out[0] = enabled ? potential_energy(s) : 0.0; }

}  // namespace talus::core
