#include "wtim/estimator/joint_fit_report.h"

#include <cstdio>

#include "wtim/estimator/residual_stats.h"

namespace wtim::estimator {

namespace {
using nlohmann::json;

double in_config_units(const JointParam& p, double si) { return si / param_info(p.id).config_to_si; }

json param_json(const JointParam& p) {
  return {{"value", in_config_units(p, p.value_si)},
          {"std", in_config_units(p, p.std_si)},
          {"identifiable", p.identifiable},
          {"std_over_prior_std", p.std_ratio},
          {"prior", {{"mean", in_config_units(p, p.prior_mean_si)}, {"std", in_config_units(p, p.prior_std_si)}}}};
}

/// "soil.cohesion" for a shared entry, "dataset 2: wheel.radius" for an own one.
std::string entry_name(const JointParam& p) {
  const std::string path = param_info(p.id).path;
  return p.dataset < 0 ? path : "dataset " + std::to_string(p.dataset + 1) + ": " + path;
}

json agreement_json(const JointAgreement& a) {
  json out = {{"tested", a.tested}, {"verdict", agreement_verdict(a)}};
  if (!a.tested) {
    out["untested_reason"] = a.untested_reason;
    return out;
  }
  out["agree"] = a.agree();
  out["joint_chi2"] = a.joint_chi2;
  out["alone_chi2"] = a.alone_chi2;
  out["delta_chi2"] = a.delta_chi2;
  out["dof"] = a.dof;
  out["scale"] = a.scale;
  out["p_value"] = a.p_value;
  out["alpha"] = kAgreementAlpha;
  out["test"] = "delta chi2 = chi2(joint) - sum chi2(alone), of the robust (Huber) chi2 the fits minimise, divided by scale (the alone fits' pooled chi2/dof when "
                "it exceeds the stated noise), against chi-square with shared x (datasets - 1) dof";
  return out;
}

json dataset_json(const JointFitResult& r, std::size_t d, const FitReportInputs& in) {
  const JointDataset& ds = r.datasets[d];
  json own = json::object();
  for (const JointParam& p : r.params) {
    if (p.dataset == static_cast<int>(d)) own[param_info(p.id).path] = param_json(p);
  }
  const int free = ds.alone.free.size();
  const int dof = ds.measurements - free;
  const json rejected = rejected_rows_json(in, ds.rejected_samples);
  return {{"config", in.config_path},
          {"data", in.data_path},
          {"params", own},
          {"rms", channel_rms_json(ds.channels)},
          {"chi2", ds.chi2},
          {"chi2_per_dof", dof > 0 ? ds.chi2 / dof : 0.0},
          {"samples",
           {{"rows_read", in.rows_read},
            {"rejected_rows", rejected.size()},
            {"rejected", rejected},
            {"used", ds.samples_used},
            {"without_channels", ds.samples_without_channels},
            {"model_failed", ds.samples_failed}}},
          {"notes", in.notes},
          {"alone", fit_report_json(ds.alone, in)}};
}

/// The shared block of the joint correlation, in the order of r.shared.
Eigen::MatrixXd shared_correlation(const JointFitResult& r) {
  const int k = r.shared.size();
  return r.posterior.correlation.topLeftCorner(k, k);
}
}  // namespace

std::string agreement_verdict(const JointAgreement& a) {
  if (!a.tested) return "not tested: " + a.untested_reason;
  char p[32];
  std::snprintf(p, sizeof p, "%.2g", a.p_value);
  if (a.agree()) return std::string("the datasets agree on the shared parameters (p = ") + p + ")";
  return std::string("the datasets disagree on the shared parameters (p = ") + p +
         "): one set of them does not explain every dataset; compare each dataset's fit alone";
}

nlohmann::json joint_fit_report_json(const JointFitResult& r, const std::vector<FitReportInputs>& in) {
  json out;
  out["failed"] = r.failed;
  if (r.failed) out["failure"] = r.failure;
  out["joint"] = true;
  json free = json::array(), params = json::object(), names = json::array();
  for (int i = 0; i < r.shared.size(); ++i) free.push_back(r.shared.path(i));
  for (const JointParam& p : r.params) {
    names.push_back(entry_name(p));
    if (p.dataset < 0) params[param_info(p.id).path] = param_json(p);
  }
  out["free"] = free;
  out["shared"] = free;
  out["params"] = params;
  out["correlation"] = matrix_json(shared_correlation(r));
  out["identifiable"] = r.posterior.all_identifiable() && !r.failed;
  out["covariance_kind"] = covariance_kind_name(r.covariance_kind);
  out["covariance_scale"] = r.covariance_scale;
  out["joint_vector"] = {{"names", names}, {"correlation", matrix_json(r.posterior.correlation)}};
  out["chi2_per_dof"] = r.chi2_per_dof;
  out["dof"] = r.dof;
  out["residual_consistent"] = chi2_consistent(r.chi2_per_dof * r.dof, r.dof);
  out["agreement"] = agreement_json(r.agreement);
  out["solver"] = {{"iterations", r.total_iterations},
                   {"solves", r.solves},
                   {"converged", r.solve.converged && !r.failed},
                   {"termination", r.solve.termination},
                   {"message", r.solve.message},
                   {"time_s", r.solve.solver_time_s}};
  out["prior_source"] = r.datasets.empty() ? json(nullptr) : json(r.datasets[0].alone.prior.source);
  json datasets = json::array();
  for (std::size_t d = 0; d < r.datasets.size(); ++d) datasets.push_back(dataset_json(r, d, in[d]));
  out["datasets"] = datasets;
  out["notes"] = {"the shared parameters' prior and the [fit] settings are the first dataset's",
                  "the joint covariance is not a sandwich: rows are taken as independent across and within datasets"};
  return out;
}

}  // namespace wtim::estimator
