// The JSON report of a joint fit (`wtim fit` with several --config/--data
// pairs and --shared), in config units (phi in deg).  Its top level reads
// as a single fit's of the shared parameters (free, params, correlation), so
// that it serves as `wtim diagnose --reference`; the datasets' own
// parameters, their residuals and each dataset's fit alone are under
// `datasets`, and the whole joint covariance under `joint_vector`.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "wtim/estimator/fit_report.h"
#include "wtim/estimator/joint_fit.h"

namespace wtim::estimator {

/// `in`: one entry per dataset, in the order of the fit.
nlohmann::json joint_fit_report_json(const JointFitResult& r, const std::vector<FitReportInputs>& in);

/// The agreement test in words ("the datasets agree on the shared
/// parameters (p = 0.42)").
std::string agreement_verdict(const JointAgreement& a);

}  // namespace wtim::estimator
