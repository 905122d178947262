// A joint fit over several datasets that share parameters (issue 15, item
// 3): one soil for every dataset, the wheel of each.  A testbed user
// calibrates the soil on one wheel and asks what another wheel adds; or
// pools two wheels on one soil for a tighter soil.
//
// Each dataset keeps its own model (its wheel, its options), noise, prior
// and samples.  Every dataset frees the same parameters; those named shared
// are one vector for all, the others are each dataset's own.  The joint
// vector is the shared parameters, then each dataset's own in turn.
//
// - Each dataset is first fitted alone (fit_batch, with its multi-start).
//   Those fits give the joint start (the shared parameters at the
//   information-weighted mean of their estimates) and the agreement test.
// - One Ceres problem holds every dataset's rows; their sinkages are
//   eliminated by the Schur complement as in a single fit.
// - The posterior sums each dataset's marginal information, embedded in the
//   joint vector: the datasets' errors are independent.  The shared
//   parameters' prior is the first dataset's; the own ones' their dataset's.
#pragma once

#include <string>
#include <vector>

#include "wtim/estimator/batch_fit.h"

namespace wtim::estimator {

struct JointFitInput {
  std::vector<FitInput> datasets;  ///< at least two, each freeing the same parameters
  FreeParameters shared;           ///< a subset of the datasets' free parameters
};

/// One entry of the joint vector, SI.
struct JointParam {
  Param id{};
  int dataset = -1;  ///< whose own parameter it is; -1 for a shared one
  double value_si = 0.0;
  double std_si = 0.0;
  double prior_mean_si = 0.0;
  double prior_std_si = 0.0;
  double std_ratio = 1.0;  ///< posterior std / prior std
  bool identifiable = false;
};

/// A dataset at the joint solution.
struct JointDataset {
  FitResult alone;  ///< its fit on its own (the start, and the agreement test's reference)
  Params<double> params;  ///< every parameter at the joint solution, SI
  std::array<ChannelReport, kNumChannels> channels;
  std::vector<RejectedSample> rejected_samples;  ///< indices into its FitInput::samples
  int samples_used = 0;
  int samples_failed = 0;
  int samples_without_channels = 0;
  double chi2 = 0.0;  ///< its data chi2 at the joint solution
  int measurements = 0;
};

/// The datasets disagree on the shared parameters when the test's p-value
/// is below this: one joint fit in a hundred of datasets that do agree is
/// called disagreeing.
constexpr double kAgreementAlpha = 0.01;

/// Do the datasets agree on the shared parameters?  The likelihood-ratio
/// test of one shared vector against one per dataset: delta chi2 =
/// chi2(joint) - sum chi2(alone), chi-square with shared x (datasets - 1)
/// dof when they agree (to first order, at the stated noise).  The chi2 is
/// the robust one the fits minimise (Huber), with the joint fit's sigmas
/// for both.  When the alone fits' residuals exceed the stated noise, delta
/// chi2 is divided by their pooled chi2/dof first (`scale`).
struct JointAgreement {
  bool tested = false;
  std::string untested_reason;  ///< e.g. an alone fit failed
  double joint_chi2 = 0.0;      ///< robust, summed over the datasets
  double alone_chi2 = 0.0;      ///< the same at each dataset's own solution
  double delta_chi2 = 0.0;
  int dof = 0;
  double scale = 1.0;
  double p_value = 1.0;
  bool agree() const { return !tested || p_value >= kAgreementAlpha; }
};

struct JointFitResult {
  /// As FitResult::failed: the joint solve failed, ran out of budget away
  /// from its optimum, or its posterior is not well posed.
  bool failed = false;
  std::string failure;
  FreeParameters shared;
  std::vector<JointParam> params;  ///< the joint vector: shared, then each dataset's own
  Posterior posterior;             ///< over the joint vector
  CovarianceKind covariance_kind = CovarianceKind::kStatedNoise;
  double covariance_scale = 1.0;
  SolveOutcome solve;
  int total_iterations = 0;
  int solves = 0;
  double chi2_per_dof = 0.0;
  int dof = 0;
  JointAgreement agreement;
  std::vector<JointDataset> datasets;
};

/// Throws FitError for input that cannot be fitted, naming the dataset
/// ("dataset 2: too few samples ...") or the parameters.
JointFitResult fit_joint(JointFitInput input, const BatchFitSettings& settings = {});

}  // namespace wtim::estimator
