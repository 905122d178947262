#include "wtim/estimator/prior.h"


namespace wtim::estimator {

double weak_prior_std(Param id, double value_si) { return param_info(id).prior.sigma_at(value_si); }

Prior weak_prior(const FreeParameters& free, const Params<double>& params) {
  Prior prior;
  prior.source = "weak default";
  for (int i = 0; i < free.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    prior.mean_si[k] = params[free.id(i)];
    prior.std_si[k] = weak_prior_std(free.id(i), params[free.id(i)]);
  }
  return prior;
}

}  // namespace wtim::estimator
