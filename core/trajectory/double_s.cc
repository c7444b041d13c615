#include "core/trajectory/double_s.h"

#include <algorithm>
#include <cmath>

namespace synergos::trajectory {

DoubleS MakeDoubleS(double distance, double max_velocity, double max_acceleration, double max_jerk) {
  const double d = distance, vm = max_velocity, am = max_acceleration, jm = max_jerk;
  DoubleS law;
  law.distance = d;
  if (!(d > 0.0)) return law;
  double tj, ta, tv;
  // Can the acceleration limit be reached before the velocity limit?
  if (vm * jm >= am * am) {
    tj = am / jm;
    ta = tj + vm / am;
  } else {
    tj = std::sqrt(vm / jm);
    ta = 2.0 * tj;
  }
  tv = d / vm - ta;
  if (tv < 0.0) {
    // The velocity limit is not reached: shorter acceleration part, no cruise.
    tv = 0.0;
    if (d >= 2.0 * am * am * am / (jm * jm)) {
      tj = am / jm;
      ta = 0.5 * tj + std::sqrt(0.25 * tj * tj + d / am);
    } else {
      tj = std::cbrt(d / (2.0 * jm));
      ta = 2.0 * tj;
    }
  }
  law.jerk_time = tj;
  law.acceleration_time = ta;
  law.cruise_time = tv;
  const std::array<double, 7> lengths = {tj, ta - 2.0 * tj, tj, tv, tj, ta - 2.0 * tj, tj};
  law.jerk = {jm, 0.0, -jm, 0.0, -jm, 0.0, jm};
  double t = 0.0, s = 0.0, v = 0.0, a = 0.0;
  for (int i = 0; i < 7; ++i) {
    law.phase_start[i] = t;
    law.s0[i] = s;
    law.v0[i] = v;
    law.a0[i] = a;
    const double h = std::max(0.0, lengths[i]);
    const double j = law.jerk[i];
    s += v * h + a * h * h / 2.0 + j * h * h * h / 6.0;
    v += a * h + j * h * h / 2.0;
    a += j * h;
    t += h;
  }
  law.phase_start[7] = t;
  law.duration = t;
  return law;
}

void DoubleS::Evaluate(double t, double& s, double& v, double& a) const {
  if (t >= duration) {
    s = distance;
    v = 0.0;
    a = 0.0;
    return;
  }
  if (t < 0.0) t = 0.0;
  int i = 6;
  while (i > 0 && phase_start[i] > t) --i;
  const double h = t - phase_start[i];
  const double j = jerk[i];
  s = s0[i] + v0[i] * h + a0[i] * h * h / 2.0 + j * h * h * h / 6.0;
  v = v0[i] + a0[i] * h + j * h * h / 2.0;
  a = a0[i] + j * h;
  if (s > distance) s = distance;
}

}  // namespace synergos::trajectory
