#include "wtim/lab/plate_sinkage_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "soil_test_least_squares.h"
#include "wtim/stress.h"

namespace wtim::lab {

namespace {

/// Residual of one reading: (p - (k_c / b + k_phi) z^n) / sigma, Bekker's law
/// as the model has it (firmware_lib stress.h), with the moduli scaled to
/// order one so that the Jacobian's columns are comparable.
struct PlateResidual {
  double b, z, p, sigma, kc_scale, kphi_scale;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (T(p) - bekker_plate_pressure_Pa(T(x[0] * kc_scale), T(x[1] * kphi_scale), x[2], T(b), T(z))) / sigma;
    return true;
  }
};

/// Start values, linear: ln p = a_g + n ln z (one intercept per width group),
/// then k_g = exp(a_g) = k_c / b_g + k_phi.
void start_values(const std::vector<PlateReading>& rs, const std::vector<double>& widths, double* k_c, double* k_phi,
                  double* n) {
  const auto groups = static_cast<Eigen::Index>(widths.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rs.size()), groups + 1);
  Eigen::VectorXd y(static_cast<Eigen::Index>(rs.size()));
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    A(row, width_group(widths, rs[i].plate_width_m)) = 1.0;
    A(row, groups) = std::log(rs[i].sinkage_m);
    y[row] = std::log(rs[i].pressure_Pa);
  }
  const Eigen::VectorXd a = A.colPivHouseholderQr().solve(y);
  *n = std::clamp(a[groups], 0.1, 3.0);
  if (groups < 2) {
    *k_c = 0.0;
    *k_phi = std::exp(a[0]);
    return;
  }
  Eigen::MatrixXd B(groups, 2);
  Eigen::VectorXd k(groups);
  for (Eigen::Index g = 0; g < groups; ++g) {
    B(g, 0) = 1.0 / widths[static_cast<std::size_t>(g)];
    B(g, 1) = 1.0;
    k[g] = std::exp(a[g]);
  }
  const Eigen::Vector2d kk = B.colPivHouseholderQr().solve(k);
  *k_c = kk[0];
  *k_phi = kk[1];
}

}  // namespace

std::vector<double> distinct_widths(const std::vector<PlateReading>& rs) {
  std::vector<double> w;
  for (const PlateReading& r : rs) w.push_back(r.plate_width_m);
  std::sort(w.begin(), w.end());
  std::vector<double> out;
  for (double b : w) {
    if (out.empty() || b > kDistinctWidthRatio * out.back()) out.push_back(b);
  }
  return out;
}

int width_group(const std::vector<double>& widths, double b) {
  for (std::size_t g = widths.size(); g-- > 0;) {
    if (b >= widths[g]) return static_cast<int>(g);
  }
  return 0;
}

PlateSinkageFit fit_plate_sinkage(const std::vector<PlateReading>& rs) {
  if (rs.size() < 3)
    throw std::invalid_argument("plate sinkage: " + std::to_string(rs.size()) + " readings, need >= 3");
  const auto [zmin, zmax] = std::minmax_element(
      rs.begin(), rs.end(), [](const PlateReading& a, const PlateReading& b) { return a.sinkage_m < b.sinkage_m; });
  if (!(zmax->sinkage_m > zmin->sinkage_m)) {
    throw std::invalid_argument("plate sinkage: every reading has sinkage_m = " + std::to_string(zmin->sinkage_m) +
                                ": the exponent n is undetermined");
  }
  PlateSinkageFit f;
  f.widths_m = distinct_widths(rs);
  f.separable = f.widths_m.size() >= 2;
  double k_c = 0.0, k_phi = 0.0, n = 1.0;
  start_values(rs, f.widths_m, &k_c, &k_phi, &n);
  const double b0 = f.widths_m.front();
  const double k_eq0 = std::max(1e-9, std::abs(k_c / b0 + k_phi));
  const double kc_scale = k_eq0 * b0, kphi_scale = k_eq0;

  const bool own_sigma = std::all_of(rs.begin(), rs.end(), [](const PlateReading& r) { return r.pressure_std_Pa; });
  double x[3] = {k_c / kc_scale, k_phi / kphi_scale, n};
  const auto residual_of = [&](const PlateReading& r) {
    return PlateResidual{r.plate_width_m, r.sinkage_m,  r.pressure_Pa, own_sigma ? *r.pressure_std_Pa : 1.0,
                         kc_scale,        kphi_scale};
  };
  detail::RobustReadings readings([&] {
    std::vector<double> out;
    for (const PlateReading& r : rs) {
      double res = 0.0;
      residual_of(r)(x, &res);
      out.push_back(res);
    }
    return out;
  });
  ceres::Problem problem;
  for (const PlateReading& r : rs) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PlateResidual, 1, 3>(new PlateResidual{residual_of(r)}),
                             readings.add(), x);
  }
  problem.SetParameterLowerBound(x, 2, 0.01);
  problem.SetParameterUpperBound(x, 2, 5.0);
  // One width sees only k_c / b + k_phi: hold k_c at 0 so that k_phi carries it.
  if (!f.separable) problem.SetManifold(x, new ceres::SubsetManifold(3, {0}));
  const detail::LeastSquaresSolution s =
      detail::solve_block(&problem, x, 3, f.separable ? 3 : 2, &readings,
                          own_sigma ? SigmaSource::kColumn : SigmaSource::kResiduals, &f.quality);
  std::vector<double> raw;
  for (const PlateReading& r : rs) {
    double res = 0.0;
    PlateResidual{r.plate_width_m, r.sinkage_m, r.pressure_Pa, 1.0, kc_scale, kphi_scale}(x, &res);
    raw.push_back(res);
  }
  f.quality.rms_Pa = detail::inlier_rms(raw, s.outliers);
  for (int i : s.outliers) f.quality.outlier_lines.push_back(rs[static_cast<std::size_t>(i)].line);

  const auto sd = [&](int i) { return std::sqrt(std::max(0.0, s.covariance(i, i))); };
  f.n = detail::estimate_of(Param::kSinkageExponent, x[2], sd(2), s.covariance_ok);
  const double kc = x[0] * kc_scale, kphi = x[1] * kphi_scale;
  f.k_equivalent = kc / b0 + kphi;
  if (f.separable) {
    f.k_c = detail::estimate_of(Param::kKc, kc, kc_scale * sd(0), s.covariance_ok);
    f.k_phi = detail::estimate_of(Param::kKphi, kphi, kphi_scale * sd(1), s.covariance_ok);
    const double var = s.covariance(0, 0) * kc_scale * kc_scale / (b0 * b0) +
                       s.covariance(1, 1) * kphi_scale * kphi_scale +
                       2.0 * s.covariance(0, 1) * kc_scale * kphi_scale / b0;
    f.k_equivalent_std = std::sqrt(std::max(0.0, var));
    if (sd(0) > 0.0 && sd(1) > 0.0) f.correlation_kc_kphi = s.covariance(0, 1) / (sd(0) * sd(1));
  } else {
    f.k_equivalent_std = kphi_scale * sd(1);
    const std::string why = "not separable: all plates have width " + std::to_string(b0) +
                            " m, which sees only k_c / b + k_phi (test a second width)";
    for (auto [e, id] : {std::pair{&f.k_c, Param::kKc}, std::pair{&f.k_phi, Param::kKphi}}) {
      e->id = id;
      e->identifiable = false;
      e->note = why;
    }
  }
  return f;
}

}  // namespace wtim::lab
