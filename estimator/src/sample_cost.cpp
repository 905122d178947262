#include "wtim/estimator/sample_cost.h"

#include <stdexcept>

namespace wtim::estimator {

namespace {
template <int N>
ceres::CostFunction* make_fixed(const Params<double>& fixed, const ModelOptions& options, const FreeParameters& free,
                                const FitSample& sample, const ResidualSettings& settings,
                                const ResidualWhitening* whitening) {
  std::array<Param, N> ids{};
  for (int i = 0; i < N; ++i) ids[static_cast<std::size_t>(i)] = free.id(i);
  return new ceres::AutoDiffCostFunction<SampleCost<N>, kSampleResiduals, N, 1>(
      new SampleCost<N>(fixed, options, ids, sample, settings, whitening));
}
}  // namespace

ceres::CostFunction* make_sample_cost(const Params<double>& fixed, const ModelOptions& options,
                                      const FreeParameters& free, const FitSample& sample,
                                      const ResidualSettings& settings, const ResidualWhitening* whitening) {
  static_assert(kMaxFreeParams == 6, "extend the dispatch below with kMaxFreeParams");
  switch (free.size()) {
    case 1:
      return make_fixed<1>(fixed, options, free, sample, settings, whitening);
    case 2:
      return make_fixed<2>(fixed, options, free, sample, settings, whitening);
    case 3:
      return make_fixed<3>(fixed, options, free, sample, settings, whitening);
    case 4:
      return make_fixed<4>(fixed, options, free, sample, settings, whitening);
    case 5:
      return make_fixed<5>(fixed, options, free, sample, settings, whitening);
    case 6:
      return make_fixed<6>(fixed, options, free, sample, settings, whitening);
    default:
      break;
  }
  throw std::invalid_argument("make_sample_cost: 1.." + std::to_string(kMaxFreeParams) + " free parameters");
}

}  // namespace wtim::estimator
