#include "wtim/lab/shear_test_fit.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "soil_test_least_squares.h"
#include "wtim/stress.h"

namespace wtim::lab {

namespace {

constexpr double kSameNormalStress = 1e-6;  ///< relative: rows of one curve without a label
constexpr double kJanosiRise = 0.632;       ///< 1 - 1/e: tau(K) / tau_max of Janosi's law

/// x = (c / c_scale, phi [rad], K / K_scale) for Janosi or
///     (c / c_scale, phi [rad], K_r, K_w / K_scale) for Wong.
struct ShearReadingFit {
  double sigma_n, j, tau, sigma, c_scale, k_scale;
};

template <bool kWong>
struct ShearResidual : ShearReadingFit {
  static constexpr int kParams = kWong ? 4 : 3;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    using std::tan;
    const T tau_max = x[0] * c_scale + T(sigma_n) * tan(x[1]);
    if constexpr (kWong) {
      r[0] = (T(tau) - wong_shear(tau_max, T(j), x[2], x[3] * k_scale)) / sigma;
    } else {
      r[0] = (T(tau) - janosi_shear(tau_max, T(j), x[2] * k_scale)) / sigma;
    }
    return true;
  }
};

template <bool kWong>
void add_residual(const ShearReadingFit& f, ceres::Problem* problem, ceres::LossFunction* loss, double* x) {
  using R = ShearResidual<kWong>;
  problem->AddResidualBlock(new ceres::AutoDiffCostFunction<R, 1, R::kParams>(new R{f}), loss, x);
}

/// measured - fitted [Pa] of one reading.
double raw_residual(const ShearReadingFit& f, bool wong, const double* x) {
  ShearReadingFit unit = f;
  unit.sigma = 1.0;
  double r = 0.0;
  if (wong) {
    ShearResidual<true>{unit}(x, &r);
  } else {
    ShearResidual<false>{unit}(x, &r);
  }
  return r;
}

/// The curve's peak, its largest reading that is not a spike.  A spike
/// stands above both neighbours (in displacement order) by more than
/// kOutlierScales robust scales of the curve's successive differences: one
/// absurd reading (1e6 Pa) would otherwise be the peak, move the Mohr-Coulomb
/// envelope and start the fit far from the data.  A clean curve has none, and
/// keeps its maximum.
void robust_peak(const std::vector<ShearReading>& rs, const std::vector<int>& curve_of, int k, ShearCurve* c) {
  std::vector<const ShearReading*> mine;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    if (curve_of[i] == k) mine.push_back(&rs[i]);
  }
  if (mine.size() < 3) return;  // no neighbours to judge by: the maximum, as grouped
  std::stable_sort(mine.begin(), mine.end(), [](const ShearReading* a, const ShearReading* b) {
    return a->shear_displacement_m < b->shear_displacement_m;
  });
  std::vector<double> steps;
  for (std::size_t i = 0; i + 1 < mine.size(); ++i) steps.push_back(mine[i + 1]->shear_stress_Pa - mine[i]->shear_stress_Pa);
  const double limit = detail::kOutlierScales * estimator::robust_sigma(steps);
  const ShearReading* peak = nullptr;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const double tau = mine[i]->shear_stress_Pa;
    const double left = i > 0 ? mine[i - 1]->shear_stress_Pa : mine[i + 1]->shear_stress_Pa;
    const double right = i + 1 < mine.size() ? mine[i + 1]->shear_stress_Pa : mine[i - 1]->shear_stress_Pa;
    const bool spike = tau - std::max(left, right) > limit;
    if (!spike && (peak == nullptr || tau > peak->shear_stress_Pa)) peak = mine[i];
  }
  if (peak == nullptr) return;
  c->peak_shear_stress_Pa = peak->shear_stress_Pa;
  c->peak_displacement_m = peak->shear_displacement_m;
}

std::vector<ShearCurve> group_curves(const std::vector<ShearReading>& rs, std::vector<int>* curve_of) {
  const bool labelled = std::any_of(rs.begin(), rs.end(), [](const ShearReading& r) { return !r.test.empty(); });
  std::vector<ShearCurve> curves;
  for (const ShearReading& r : rs) {
    auto it = std::find_if(curves.begin(), curves.end(), [&](const ShearCurve& c) {
      return labelled ? c.test == r.test
                      : std::abs(c.normal_stress_Pa - r.normal_stress_Pa) <= kSameNormalStress * r.normal_stress_Pa;
    });
    if (it == curves.end()) {
      ShearCurve c;
      c.test = labelled ? r.test : "sigma_n = " + std::to_string(r.normal_stress_Pa) + " Pa";
      c.normal_stress_Pa = r.normal_stress_Pa;
      c.peak_shear_stress_Pa = r.shear_stress_Pa;
      c.peak_displacement_m = r.shear_displacement_m;
      curves.push_back(c);
      it = curves.end() - 1;
    } else if (labelled &&
               std::abs(it->normal_stress_Pa - r.normal_stress_Pa) > kSameNormalStress * r.normal_stress_Pa) {
      throw std::invalid_argument("shear test '" + r.test + "': line " + std::to_string(r.line) +
                                  " has normal_stress_Pa " + std::to_string(r.normal_stress_Pa) + ", the curve's is " +
                                  std::to_string(it->normal_stress_Pa));
    }
    ++it->readings;
    if (r.shear_stress_Pa > it->peak_shear_stress_Pa) {
      it->peak_shear_stress_Pa = r.shear_stress_Pa;
      it->peak_displacement_m = r.shear_displacement_m;
    }
  }
  std::sort(curves.begin(), curves.end(),
            [](const ShearCurve& a, const ShearCurve& b) { return a.normal_stress_Pa < b.normal_stress_Pa; });
  for (const ShearReading& r : rs) {
    for (std::size_t k = 0; k < curves.size(); ++k) {
      if (labelled
              ? curves[k].test == r.test
              : std::abs(curves[k].normal_stress_Pa - r.normal_stress_Pa) <= kSameNormalStress * r.normal_stress_Pa) {
        curve_of->push_back(static_cast<int>(k));
        break;
      }
    }
  }
  for (std::size_t k = 0; k < curves.size(); ++k) robust_peak(rs, *curve_of, static_cast<int>(k), &curves[k]);
  return curves;
}

/// tau_peak = c + sigma_n tan(phi): linear least squares (Eigen), sigma from the scatter.
MohrCoulombEnvelope envelope_of(const std::vector<ShearCurve>& curves) {
  const auto m = static_cast<Eigen::Index>(curves.size());
  Eigen::MatrixXd X(m, 2);
  Eigen::VectorXd y(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    X(i, 0) = 1.0;
    X(i, 1) = curves[static_cast<std::size_t>(i)].normal_stress_Pa;
    y[i] = curves[static_cast<std::size_t>(i)].peak_shear_stress_Pa;
  }
  const Eigen::Vector2d beta = X.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd res = y - X * beta;
  MohrCoulombEnvelope e;
  e.rms_Pa = std::sqrt(res.squaredNorm() / static_cast<double>(m));
  const bool has_sigma = m > 2;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  if (has_sigma) cov = (X.transpose() * X).inverse() * (res.squaredNorm() / static_cast<double>(m - 2));
  const double phi = std::atan(beta[1]);
  const double phi_std = std::sqrt(cov(1, 1)) / (1.0 + beta[1] * beta[1]);
  e.cohesion = detail::estimate_of(Param::kCohesion, beta[0], std::sqrt(cov(0, 0)), has_sigma);
  e.friction_angle = detail::estimate_of(Param::kFrictionAngle, phi, phi_std, has_sigma);
  if (!has_sigma) {
    e.cohesion.note = e.friction_angle.note =
        "two curves: the line is exact, its scatter unknown (test a third normal stress)";
  }
  return e;
}

/// The displacement of each curve's first reading at or beyond `fraction` of its peak; the median.
double median_rise_displacement(const std::vector<ShearReading>& rs, const std::vector<int>& curve_of,
                                const std::vector<ShearCurve>& curves, double fraction) {
  std::vector<double> js;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    double best = curves[k].peak_displacement_m;
    for (std::size_t i = 0; i < rs.size(); ++i) {
      if (curve_of[i] == static_cast<int>(k) && rs[i].shear_stress_Pa >= fraction * curves[k].peak_shear_stress_Pa &&
          rs[i].shear_displacement_m > 0.0) {
        best = std::min(best, rs[i].shear_displacement_m);
      }
    }
    js.push_back(best);
  }
  std::nth_element(js.begin(), js.begin() + static_cast<std::ptrdiff_t>(js.size() / 2), js.end());
  return std::max(1e-5, js[js.size() / 2]);
}

}  // namespace

ShearTestFit fit_shear_test(const std::vector<ShearReading>& rs, ShearLaw law) {
  ShearTestFit f;
  f.law = law;
  std::vector<int> curve_of;
  f.curves = group_curves(rs, &curve_of);
  const double sigma_span =
      f.curves.empty() ? 0.0 : f.curves.back().normal_stress_Pa - f.curves.front().normal_stress_Pa;
  if (f.curves.size() < 2 || !(sigma_span > kSameNormalStress * f.curves.back().normal_stress_Pa)) {
    throw std::invalid_argument("shear test: " + std::to_string(f.curves.size()) +
                                " curve(s) of distinct normal stress; c and phi need >= 2 (better 3)");
  }
  f.envelope = envelope_of(f.curves);
  const bool wong = law == ShearLaw::kWong;
  const double tau_peak_max = f.curves.back().peak_shear_stress_Pa;
  const double c0 = std::max(0.0, *f.envelope.cohesion.value);
  const double c_scale = std::max({c0, 0.05 * std::abs(tau_peak_max), 1.0});
  const double phi0 = std::clamp(*f.envelope.friction_angle.value * kDegToRad, 1.0 * kDegToRad, 60.0 * kDegToRad);
  const double k0 = median_rise_displacement(rs, curve_of, f.curves, wong ? 1.0 : kJanosiRise);
  const double k_r0 = 0.7;
  std::vector<double> x = {c0 / c_scale, phi0};
  if (wong) x.push_back(k_r0);
  x.push_back(1.0);  // K or K_w, in units of its start k0
  const int n = static_cast<int>(x.size());

  const bool own_sigma = std::all_of(rs.begin(), rs.end(), [](const ShearReading& r) { return r.shear_stress_std_Pa; });
  ceres::Problem problem;
  const auto reading = [&](const ShearReading& r) {
    return ShearReadingFit{r.normal_stress_Pa,
                           r.shear_displacement_m,
                           r.shear_stress_Pa,
                           own_sigma ? *r.shear_stress_std_Pa : 1.0,
                           c_scale,
                           k0};
  };
  detail::RobustReadings readings([&] {
    std::vector<double> out;
    for (const ShearReading& r : rs) {
      const ShearReadingFit one = reading(r);
      out.push_back(raw_residual(one, wong, x.data()) / one.sigma);
    }
    return out;
  });
  for (const ShearReading& r : rs) {
    if (wong) {
      add_residual<true>(reading(r), &problem, readings.add(), x.data());
    } else {
      add_residual<false>(reading(r), &problem, readings.add(), x.data());
    }
  }
  problem.SetParameterLowerBound(x.data(), 0, 0.0);  // c >= 0
  problem.SetParameterLowerBound(x.data(), 1, 0.5 * kDegToRad);
  problem.SetParameterUpperBound(x.data(), 1, 70.0 * kDegToRad);
  if (wong) {
    problem.SetParameterLowerBound(x.data(), 2, 0.05);
    problem.SetParameterUpperBound(x.data(), 2, 1.0);
  }
  problem.SetParameterLowerBound(x.data(), n - 1, 1e-3);
  const detail::LeastSquaresSolution s =
      detail::solve_block(&problem, x.data(), n, n, &readings,
                          own_sigma ? SigmaSource::kColumn : SigmaSource::kResiduals, &f.quality);
  std::vector<double> raw;
  for (const ShearReading& r : rs) raw.push_back(raw_residual(reading(r), wong, x.data()));
  f.quality.rms_Pa = detail::inlier_rms(raw, s.outliers);
  for (int i : s.outliers) f.quality.outlier_lines.push_back(rs[static_cast<std::size_t>(i)].line);

  const auto sd = [&](int i) { return std::sqrt(std::max(0.0, s.covariance(i, i))); };
  f.params.push_back(detail::estimate_of(Param::kCohesion, x[0] * c_scale, sd(0) * c_scale, s.covariance_ok));
  f.params.push_back(detail::estimate_of(Param::kFrictionAngle, x[1], sd(1), s.covariance_ok));
  if (wong) {
    f.params.push_back(detail::estimate_of(Param::kResidualShearRatio, x[2], sd(2), s.covariance_ok));
    f.params.push_back(detail::estimate_of(Param::kPeakShearDisplacement, x[3] * k0, sd(3) * k0, s.covariance_ok));
  } else {
    f.params.push_back(detail::estimate_of(Param::kShearModulus, x[2] * k0, sd(2) * k0, s.covariance_ok));
  }
  return f;
}

}  // namespace wtim::lab
