// The state of a whole system at one instant: t and one BodyState per body.
// Layout of the coordinate vectors: q = (r_k, p_k) 7 per body, v = (ṙ_k, ω_k) 6 per body.
#pragma once
#include <vector>

#include "core/body.h"

namespace talus::core {

struct State {
  double t = 0.0;
  std::vector<BodyState> bodies;  // (nb)
  const BodyState& operator[](int k) const { return bodies[static_cast<size_t>(k)]; }
};

// builds a State from coordinate arrays q (7 nb) and v (6 nb); Euler parameters are normalized
void make_state(int nb, const double* q, const double* v, double t, State& s);

}  // namespace talus::core
