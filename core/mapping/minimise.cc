#include "core/mapping/minimise.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>

namespace synergos::mapping {

std::vector<double> Minimise(std::vector<double> x, const std::vector<double>& lb,
                             const std::vector<double>& ub, const std::vector<double>& step,
                             int max_evaluations, double xtol, const std::function<double(const double*)>& f,
                             double& best_value) {
  struct Data {
    const std::function<double(const double*)>* f;
    double best;
    std::vector<double> best_x;
  } data{&f, std::numeric_limits<double>::infinity(), x};
  const unsigned n = static_cast<unsigned>(x.size());
  for (unsigned k = 0; k < n; ++k) x[k] = std::clamp(x[k], lb[k], ub[k]);
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, n);
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_xtol_abs(xtol);
  opt.set_maxeval(max_evaluations);
  opt.set_initial_step(step);
  opt.set_min_objective(
      [](unsigned m, const double* v, double*, void* p) {
        auto* d = static_cast<Data*>(p);
        const double c = (*d->f)(v);
        if (c < d->best) {
          d->best = c;
          d->best_x.assign(v, v + m);
        }
        return c;
      },
      &data);
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // NOTE: a roundoff-limited run still leaves the best point seen in data.best_x.
  }
  if (!std::isfinite(data.best)) data.best = f(data.best_x.data());
  best_value = data.best;
  return data.best_x;
}

}  // namespace synergos::mapping
