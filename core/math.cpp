#include "core/math.h"

#include <cmath>

namespace talus::core {

Vec4 euler_from_rotation(const Mat3& A) {
  // pick the largest of the four squared components for a well-conditioned extraction
  const double tr = A.trace();
  const double c[4] = {1.0 + tr, 1.0 + 2.0 * A(0, 0) - tr, 1.0 + 2.0 * A(1, 1) - tr, 1.0 + 2.0 * A(2, 2) - tr};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (c[i] > c[k]) k = i;
  const double s = 0.5 * std::sqrt(c[k]);
  const double f = 0.25 / s;
  Vec4 p;
  switch (k) {
    case 0: p << s, (A(2, 1) - A(1, 2)) * f, (A(0, 2) - A(2, 0)) * f, (A(1, 0) - A(0, 1)) * f; break;
    case 1: p << (A(2, 1) - A(1, 2)) * f, s, (A(0, 1) + A(1, 0)) * f, (A(0, 2) + A(2, 0)) * f; break;
    case 2: p << (A(0, 2) - A(2, 0)) * f, (A(0, 1) + A(1, 0)) * f, s, (A(1, 2) + A(2, 1)) * f; break;
    default: p << (A(1, 0) - A(0, 1)) * f, (A(0, 2) + A(2, 0)) * f, (A(1, 2) + A(2, 1)) * f, s; break;
  }
  if (p(0) < 0.0) p = -p;
  return p;
}

}  // namespace talus::core
