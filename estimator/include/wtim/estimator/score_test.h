// The change detector's score test (issue 16, item 4): a step in the soil
// shows as a drift of the new samples' scores, g_t = A_t^T r_t (the
// innovation's gradient in the free parameters, the latent sinkage profiled
// out, window_solver.h), evaluated at a lagged reference estimate whose
// window held none of them.
//
// Over the last m samples, G = sum g_t and H_m = sum A_t^T A_t.  On an
// unchanged soil, to first order,
//
//   Var(G) = H_m^(1/2) M H_m^(1/2) + H_m C_hac H_m
//
// The first term is the noise: M = H^(-1/2) Omega H^(-1/2) relates the
// reference window's long-run score covariance Omega (HAC, sandwich.h) to its
// information H.  M = I when the stated sigma is right and errors are white;
// kappa I when every sigma is off by sqrt(kappa); and larger along the
// directions a correlated slip error moves.  So the test does not depend on
// the stated sigma being right, as the issue asks: it is normalised by the
// reference's own variance.  The second term is the reference estimate's own
// error, C_hac = C Omega C, which every new score shares.
//
//   T = G^T Var(G)^+ G,   T / p ~ F(p, nu) with p = rank Var(G)
//
// where nu = n / sum_l w_l^2 is the effective size of Omega's estimate
// (Andrews 1991).  The threshold follows from the detector's per-test alpha.
// Against a step delta of the parameters the non-centrality is about
// delta^T H_m delta: the conditional information, which is what the
// exceedance count throws away (a step at the accuracy bounds moved each
// innovation by about 1 sigma, and the count found 63 % of them in 10 s).
//
// Where a sample's stated noise has an input part (a slip error, through
// the model's total derivative, input_noise.h) as well as its output part,
// the two can be misstated by different factors: clay with the output sigma
// stated at twice the truth and the slip sigma right had 11 false alarms in
// 1 h, all from the short tests.  The whitened noise is then about the truth
// where the slip error dominates the sample and a quarter of it where the
// output noise does, so one window-wide M is right on average and wrong for
// ten samples of one part of the sweep.  Each sample's score covariance
// splits, H_t = H_out,t + H_in,t (window_solver.h), and the reference
// measures each part's factor from its own scores,
//
//   E |g_t|^2 = kappa tr H_out,t + lambda tr H_in,t
//
// (a regression of |g_t|^2 / tr H_t on the output fraction).  Everywhere the
// test used H it then uses W = kappa H_out + lambda H_in: M = W^(-1/2) Omega
// W^(-1/2), and the noise of m new samples is W_m^(1/2) M W_m^(1/2).  Without
// input noise, or when the window's samples hardly differ in their output
// fraction, kappa = lambda = 1 and W = H: the test is the one above.
//
// Robustness: the scores come from the same Huber residuals as the fit's
// (sample_cost.h), so one glitch moves G by at most about 3 sigma's worth.
// Everything here works in units of the reference's posterior sigmas
// (scale), so that Pa, rad and m do not meet in one eigen-decomposition.
#pragma once

#include <array>

#include <Eigen/Core>

#include "wtim/estimator/free_parameters.h"

namespace wtim::estimator {

using ScoreVector = Eigen::Matrix<double, kMaxFreeParams, 1>;
using ScoreMatrix = Eigen::Matrix<double, kMaxFreeParams, kMaxFreeParams>;

/// What a reference gives the test, in scaled units (theta_j / scale_j).
struct ScoreReference {
  bool ready = false;
  int free_count = 0;
  std::array<double, kMaxFreeParams> theta{};  ///< where new samples' scores are taken
  ScoreVector scale = ScoreVector::Ones();     ///< posterior sigma of each parameter
  ScoreMatrix long_run = ScoreMatrix::Zero();  ///< M
  ScoreMatrix estimate_covariance = ScoreMatrix::Zero();  ///< C_hac
  /// kappa and lambda: the measured factors of the stated output and input
  /// noise (1 and 1 when not measured).
  double output_factor = 1.0, input_factor = 1.0;
  double dof = 0.0;                                       ///< nu
  /// T above which a test of rank p alarms, by p (index 0 unused).
  std::array<double, kMaxFreeParams + 1> threshold{};
};

/// The scores behind one reference.
struct ScoreWindow {
  const double* scores = nullptr;  ///< n x k, row-major, time order (all-zero rows: failed samples)
  int n = 0;
  int free_count = 0;
  const double* information = nullptr;  ///< k x k, column-major: the window's data information H
  const double* covariance = nullptr;   ///< k x k, column-major: the model-based C = (H + P)^-1
  const double* theta = nullptr;        ///< the window's estimate
  /// k x k, column-major, optional: a scale-free reported covariance (the
  /// sandwich), a lower bound on the estimate's error.
  const double* reported_covariance = nullptr;
  /// k x k, column-major, optional: what a stated slip correlation adds to
  /// the covariance (C meat C, slip_correlation.h), added to the error.  It
  /// knows the slow errors the fit absorbed, which the window's own scores
  /// miss; its white part, C, is left out, because it holds the stated sigma
  /// (four times too wide at sigma stated x 2, and the long test lost its
  /// power on sand with rho 0.9).
  const double* added_covariance = nullptr;
  /// Optional, for the noise's split (all three or none): the part of
  /// `information` that the output noise gives, sum of A^T Q A (k x k,
  /// column-major; Q the whitened output covariance), and each sample's
  /// diagonal of A^T A and of A^T Q A (n x k, row-major).  None: one noise
  /// factor of one (the online estimator's choice under a stated slip
  /// correlation, whose variance is not a per-sample moment).
  const double* output_information = nullptr;
  const double* information_diagonals = nullptr;
  const double* output_diagonals = nullptr;
};

/// Older out-of-sample scores of the same detector (time order), whose
/// long-run covariance bounds M from below: the fit absorbs the slow part of
/// a correlated error from its own residuals, not from the next samples'.
struct ScoreHistory {
  const double* scores = nullptr;  ///< n x k, row-major
  int n = 0;
  ScoreMatrix information_sum = ScoreMatrix::Zero();
  ScoreMatrix output_information_sum = ScoreMatrix::Zero();  ///< its output part
};

/// Not ready when there are fewer than 2k + 2 scores, the information is
/// empty, or nu leaves no degree of freedom for the F test.  Allocates
/// (once per solve, as the solve does).
ScoreReference measure_score_reference(const ScoreWindow& window, const ScoreHistory& history, double alpha);

struct ScoreStatistic {
  double t = 0.0;
  int rank = 0;
  double ratio = 0.0;  ///< t / threshold: >= 1 alarms
};
/// T of a sum of new scores, informations and their output parts (SI
/// units, as pushed).
ScoreStatistic score_statistic(const ScoreReference& r, const ScoreVector& score_sum, const ScoreMatrix& information_sum,
                               const ScoreMatrix& output_information_sum);

}  // namespace wtim::estimator
