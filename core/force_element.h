// A force element adds applied forces and moments into the force vector g of Eq. (1):
// body k's block is (f_k, n_k) at rows 6k..6k+5, global coordinates. Force elements only add.
#pragma once
#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "core/state.h"

namespace talus::core {

class ForceElement {
 public:
  virtual ~ForceElement() = default;
  virtual std::string_view type() const = 0;
  virtual void add_forces(const State& s, Eigen::Ref<Eigen::VectorXd> g) const = 0;
  // stored (potential) energy of a conservative element, J
  virtual double potential_energy(const State&) const { return 0.0; }
  // power of a dissipative element (≤ 0), W; the system integrates it into the dissipated work
  virtual double dissipated_power(const State&) const { return 0.0; }

  std::string name;
};

}  // namespace talus::core
