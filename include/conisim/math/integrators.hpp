#pragma once
// Fixed-step explicit integrators. Fixed-size Eigen vectors in, no allocation.

namespace conisim {

/// Classical 4th-order Runge-Kutta step of x' = f(x) over h.
template <class Vec, class F> Vec rk4_step(const Vec& x, double h, F&& f) {
  const Vec k1 = f(x);
  const Vec k2 = f(Vec(x + (0.5 * h) * k1));
  const Vec k3 = f(Vec(x + (0.5 * h) * k2));
  const Vec k4 = f(Vec(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace conisim
