#include "wtim/estimator/fit_sample.h"

namespace wtim::estimator {

FitSample to_fit_sample(const Measurement& m) {
  FitSample s;
  s.time_s = m.time_s.value_or(0.0);
  s.slip = m.slip;
  s.slip_angle_rad = m.slip_angle_rad;
  s.load_N = m.load_N;
  s.wheel = m.wheel;
  if (m.omega_rad_s) {
    s.omega_rad_s = *m.omega_rad_s;
    s.has_omega = true;
  }
  // The inputs' noise stated in the row itself (the speeds' need the wheel
  // radius: noise_model.h's overload resolves them).
  s.input_sigma[static_cast<std::size_t>(Input::kSlip)] = m.input_std.slip.value_or(0.0);
  s.input_sigma[static_cast<std::size_t>(Input::kSlipAngle)] = m.input_std.slip_angle_rad.value_or(0.0);
  s.input_sigma[static_cast<std::size_t>(Input::kLoad)] = m.input_std.load_N.value_or(0.0);
  for (int c = 0; c < kNumChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (!m.value[i]) continue;
    s.set(c, *m.value[i]);
    if (m.sigma[i]) {
      s.sigma[i] = *m.sigma[i];
      s.has_sigma[i] = true;
    }
  }
  return s;
}

}  // namespace wtim::estimator
