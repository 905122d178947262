// Noise on a sample's inputs, not only on its outputs (issue 16, item 1).
//
// Slip comes from a wheel speed and a ground speed, the load from a load cell
// or a static split, the slip angle from a velocity: all measured.  Their
// noise reaches the residuals through the model's total derivative at the
// load equilibrium, the sinkage following the load (implicit function
// theorem on F_z(h, s, beta) = W):
//
//   dh/du = -(dF_z/du) / (dF_z/dh)   (u = s, beta);   dh/dW = 1 / (dF_z/dh)
//   G_cu  = dy_c/du + dy_c/dh dh/du
//
// and the residual covariance of the sample becomes
//
//   Sigma = diag(sigma_c^2) + G diag(sigma_u^2) G^T   (u = s, beta)
//
// (the effective-variance method, Orear 1982; first order in sigma_u).  The
// load is not among them: its sigma softens the equilibrium residual
// instead, which is exact (sample_cost.h); G's load column is kept for the
// callers that ask how a channel moves with the load.  A
// slip error moves drawbar pull and torque together, so Sigma is not diagonal:
// the residuals are whitened by its Cholesky factor, r_w = L^-1 r.  G is
// evaluated at the current estimate and held fixed through a solve, as the
// method prescribes; the fits refresh it between solves (batch) or when the
// estimate has moved (online).
#pragma once

#include <array>

#include <Eigen/Core>

#include "wtim/estimator/fit_sample.h"
#include "wtim/estimator/free_parameters.h"
#include "wtim/params.h"

namespace wtim::estimator {

/// dy_c / du at the load equilibrium, by Channel (rows) and Input (columns),
/// in SI units.
using InputJacobian = Eigen::Matrix<double, kNumChannels, kNumInputs>;

/// Evaluates G at (p, sinkage_m) by forward-mode Jets over (h, s, beta).
/// False when the model cannot be evaluated there or F_z does not depend on h.
bool input_jacobian(const Params<double>& p, const ModelOptions& opt, const FitSample& s, double sinkage_m,
                    InputJacobian* g);

/// The whitening of one sample's channel residuals.  Inactive: the residual
/// of channel c is r_c / sigma_c (no input noise).  Active: Sigma = L L^T
/// over the present channels (absent channels are an identity block), and
/// the whitened residual is L^-1 r.
struct ResidualWhitening {
  bool active = false;
  Eigen::Matrix<double, kNumChannels, kNumChannels> chol = Eigen::Matrix<double, kNumChannels, kNumChannels>::Zero();
  Eigen::Matrix<double, kNumChannels, kNumChannels> inv_chol = Eigen::Matrix<double, kNumChannels, kNumChannels>::Zero();
  /// The estimate G was taken at, and the channel sigmas Sigma holds (the
  /// online estimator refreshes it when either has changed).
  std::array<double, kMaxFreeParams> theta{};
  std::array<double, kNumChannels> sigma{};
  /// L^-1 G_s sigma_s over the present channels: how the whitened residuals
  /// move with a one-sigma slip error.  What a slip error shared between
  /// samples does to the fit (slip_correlation.h).
  Eigen::Matrix<double, kNumChannels, 1> slip_response = Eigen::Matrix<double, kNumChannels, 1>::Zero();
  /// L^-1 G_W sigma_W: how they move with a one-sigma load error, which the
  /// fit's latent sinkage absorbs (sample_cost.h).  What an innovation at the
  /// measured load's equilibrium must have profiled out to be comparable
  /// with the window's residuals (profile_load).
  Eigen::Matrix<double, kNumChannels, 1> load_response = Eigen::Matrix<double, kNumChannels, 1>::Zero();

  bool operator==(const ResidualWhitening& o) const {
    return active == o.active && (!active || inv_chol == o.inv_chol);
  }
  bool operator!=(const ResidualWhitening& o) const { return !(*this == o); }
};

/// Sigma of `s` (resolved channel sigmas) with G: true and `w` active when
/// the sample has input noise and Sigma is positive definite.
bool make_whitening(const FitSample& s, const InputJacobian& g, ResidualWhitening* w);

/// input_jacobian then make_whitening; inactive (false) without input noise
/// or when G cannot be evaluated.  No allocation.
bool whiten_sample(const Params<double>& p, const ModelOptions& opt, const FitSample& s, double sinkage_m,
                   ResidualWhitening* w);

/// L^-1 r over the channels, r_c = 0 for absent ones (templated for Jets).
template <typename T>
std::array<T, kNumChannels> whiten(const ResidualWhitening& w, const std::array<T, kNumChannels>& raw) {
  std::array<T, kNumChannels> out{};
  for (int i = 0; i < kNumChannels; ++i) {
    T acc = T(0.0);
    for (int j = 0; j <= i; ++j) acc += T(w.inv_chol(i, j)) * raw[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = acc;
  }
  return out;
}

/// A whitened residual at the measured load's equilibrium with the load
/// error profiled out, as the fit's latent sinkage does: w - u a with
/// a = u.w / (1 + u.u), u = load_response.  Unchanged without load noise.
std::array<double, kNumChannels> profile_load(const ResidualWhitening& w, const std::array<double, kNumChannels>& white);

/// The slip's noise std from the speeds it was derived from (eq 20 via
/// wtim::slip_from_speeds, differentiated): first order in both sigmas.
double slip_sigma_from_speeds(double omega_rad_s, double ground_speed_m_s, double radius_m, double omega_std_rad_s,
                              double ground_speed_std_m_s);

/// The slip angle's noise std from a velocity sigma on both components
/// (beta = atan(-v_y / v_x)): sigma_v / |v|; 0 for a wheel at rest.
double slip_angle_sigma_from_velocity(double v_x_m_s, double v_y_m_s, double velocity_std_m_s);

}  // namespace wtim::estimator
