#include "controllers/rotation_error.h"

#include <cmath>

namespace cot::controllers {

Quaternion multiply(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Quaternion conjugate(const Quaternion& q) { return {q[0], -q[1], -q[2], -q[3]}; }

Vector3 rotation_vector(const Quaternion& q) {
  // q and −q are one rotation: take w ≥ 0 for the angle in [0, π].
  const double sign = q[0] < 0.0 ? -1.0 : 1.0;
  const double w = sign * q[0];
  const Vector3 v = {sign * q[1], sign * q[2], sign * q[3]};
  const double s = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  // θ = 2·atan2(s, w)/s · v; near the identity 2·atan2(s, w)/s → 2/w.
  const double scale = s > 1e-12 ? 2.0 * std::atan2(s, w) / s : 2.0 / w;
  return {scale * v[0], scale * v[1], scale * v[2]};
}

}  // namespace cot::controllers
