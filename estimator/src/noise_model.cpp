#include "wtim/estimator/noise_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wtim/estimator/input_noise.h"
#include "wtim/params.h"

namespace wtim::estimator {

const char* noise_source_name(NoiseSource s) {
  switch (s) {
    case NoiseSource::kAbsent:
      return "absent";
    case NoiseSource::kPerSample:
      return "per_sample";
    case NoiseSource::kConfig:
      return "config";
    case NoiseSource::kRobustEstimate:
      return "robust_residual";
  }
  return "absent";
}

NoiseConfig read_noise_config(const ConfigReader& reader) {
  NoiseConfig c;
  for (int ch = 0; ch < kNumChannels; ++ch) {
    const std::string key = std::string("noise.") + kChannelStdColumns[static_cast<std::size_t>(ch)];
    const auto v = reader.optional_number(key);
    if (!v) continue;
    if (!(*v > 0.0)) throw ConfigError(reader.source() + ": key '" + key + "' must be > 0");
    c.std[static_cast<std::size_t>(ch)] = *v;
  }
  const auto input = [&reader](const char* column) {
    const std::string key = std::string("noise.") + column;
    const auto v = reader.optional_number(key);
    if (v && !(*v > 0.0)) throw ConfigError(reader.source() + ": key '" + key + "' must be > 0");
    return v.value_or(0.0);
  };
  c.input.slip_std = input(kSlipStdColumn);
  c.input.omega_std_rad_s = input(kOmegaStdColumn);
  c.input.ground_speed_std_m_s = input(kGroundSpeedStdColumn);
  c.input.load_std_N = input(kLoadStdColumn);
  c.input.slip_angle_std_rad = input(kSlipAngleStdColumn) * kDegToRad;
  c.input.slip_correlation_time_s = input("slip_correlation_time_s");
  return c;
}

namespace {
/// Slip's std: the row's slip_std, the config's, or the speeds' through eq 20.
double slip_std(const Measurement& m, const InputNoiseConfig& cfg, double radius_m) {
  if (m.input_std.slip) return *m.input_std.slip;
  const double omega_std = m.input_std.omega_rad_s.value_or(cfg.omega_std_rad_s);
  const double speed_std = m.input_std.ground_speed_m_s.value_or(cfg.ground_speed_std_m_s);
  if (omega_std > 0.0 || speed_std > 0.0) {
    if (!m.omega_rad_s || !m.ground_speed_m_s || !(radius_m > 0.0)) {
      const char* which = omega_std > 0.0 ? kOmegaStdColumn : kGroundSpeedStdColumn;
      throw std::invalid_argument("line " + std::to_string(m.line) + ": " + which +
                                  " is stated, but slip noise from the speeds needs omega_rad_s and "
                                  "ground_speed_m_s in the row (or give slip_std)");
    }
    return slip_sigma_from_speeds(*m.omega_rad_s, *m.ground_speed_m_s, radius_m, omega_std, speed_std);
  }
  return cfg.slip_std;
}
}  // namespace

FitSample to_fit_sample(const Measurement& m, const NoiseConfig& noise, double radius_m) {
  FitSample s = to_fit_sample(m);
  s.input_sigma[static_cast<std::size_t>(Input::kSlip)] = slip_std(m, noise.input, radius_m);
  s.input_sigma[static_cast<std::size_t>(Input::kSlipAngle)] =
      m.input_std.slip_angle_rad.value_or(noise.input.slip_angle_std_rad);
  s.input_sigma[static_cast<std::size_t>(Input::kLoad)] = m.input_std.load_N.value_or(noise.input.load_std_N);
  return s;
}

std::array<double, kNumChannels> provisional_sigmas(const std::vector<FitSample>& samples) {
  std::array<double, kNumChannels> sum_sq{}, count{}, out{};
  for (const FitSample& s : samples) {
    for (int c = 0; c < kNumChannels; ++c) {
      if (!s.has(c)) continue;
      const auto i = static_cast<std::size_t>(c);
      sum_sq[i] += s.value[i] * s.value[i];
      count[i] += 1.0;
    }
  }
  constexpr std::array<double, kNumChannels> kFloor = {1e-3, 1e-3, 1e-4, 1e-5};  // N, N, N m, m
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double rms = count[i] > 0 ? std::sqrt(sum_sq[i] / count[i]) : 0.0;
    out[i] = std::max(0.05 * rms, kFloor[i]);
  }
  return out;
}

std::array<NoiseSource, kNumChannels> resolve_noise(const NoiseConfig& config,
                                                    const std::array<double, kNumChannels>& provisional,
                                                    std::vector<FitSample>* samples) {
  std::array<NoiseSource, kNumChannels> source{};
  for (int c = 0; c < kNumChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    bool present = false, lacking = false;
    for (const FitSample& s : *samples) {
      present = present || s.has(c);
      lacking = lacking || (s.has(c) && !s.has_sigma[i]);
    }
    if (!present) {
      source[i] = NoiseSource::kAbsent;
      continue;
    }
    if (!lacking) {
      source[i] = NoiseSource::kPerSample;
      continue;
    }
    const bool from_config = config.std[i] > 0.0;
    source[i] = from_config ? NoiseSource::kConfig : NoiseSource::kRobustEstimate;
    assign_sigma(c, from_config ? config.std[i] : provisional[i], samples);
  }
  return source;
}

void assign_sigma(int channel, double sigma, std::vector<FitSample>* samples) {
  const auto i = static_cast<std::size_t>(channel);
  for (FitSample& s : *samples) {
    if (s.has(channel) && !s.has_sigma[i]) s.sigma[i] = sigma;
  }
}

double robust_sigma(std::vector<double> residuals) {
  if (residuals.empty()) return 0.0;
  for (double& r : residuals) r = std::abs(r);
  const auto mid = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2);
  std::nth_element(residuals.begin(), mid, residuals.end());
  return kMadToSigma * *mid;
}

}  // namespace wtim::estimator
