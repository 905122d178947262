#include "wtim/estimator/fit_report.h"

#include "wtim/estimator/residual_stats.h"

namespace wtim::estimator {

namespace {
using nlohmann::json;

json params_json(const FitResult& r) {
  json out = json::object();
  for (int i = 0; i < r.free.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    json p;
    p["value"] = config_units(r.free, i, r.params[r.free.id(i)]);
    p["std"] = config_units(r.free, i, r.posterior.std_si[i]);
    p["identifiable"] = static_cast<bool>(r.posterior.identifiable[k]);
    p["std_over_prior_std"] = r.posterior.std_ratio[i];
    p["prior"] = {{"mean", config_units(r.free, i, r.prior.mean_si[k])},
                  {"std", config_units(r.free, i, r.prior.std_si[k])}};
    out[r.free.path(i)] = p;
  }
  return out;
}

json information_json(const FitResult& r) {
  json dirs = json::array();
  for (Eigen::Index k = 0; k < r.posterior.eigenvalues.size(); ++k) {
    json v = json::object();
    for (int i = 0; i < r.free.size(); ++i) v[r.free.path(i)] = r.posterior.eigenvectors(i, k);
    dirs.push_back({{"eigenvalue", r.posterior.eigenvalues[k]}, {"direction", v}});
  }
  return {{"normalisation",
           "D (H_data + P^-1) D with D = diag(prior std): eigenvalue 1 = the data add nothing to the prior"},
          {"identifiable_rule",
           "2 posterior std <= the parameter's accuracy target ([accuracy], default the parameter table's: phi 1.5 deg, "
           "K 15 %, c max(0.3 kPa, 30 %)); without a target, posterior std <= identifiable_ratio * prior std"},
          {"directions", dirs}};
}

json channels_json(const FitResult& r) { return channel_rms_json(r.channels); }

json solver_json(const FitResult& r) {
  return {{"iterations", r.total_iterations}, {"solves", r.solves},
          {"converged", r.solve.converged && !r.failed}, {"termination", r.solve.termination},
          {"message", r.solve.message},       {"initial_cost", r.solve.initial_cost},
          {"final_cost", r.solve.final_cost}, {"time_s", r.solve.solver_time_s}};
}

json samples_json(const FitResult& r, const FitReportInputs& in) {
  const json rejected = rejected_rows_json(in, r.rejected_samples);
  return {{"rows_read", in.rows_read},
          {"rejected_rows", rejected.size()},
          {"rejected", rejected},
          {"used", r.samples_used},
          {"without_channels", r.samples_without_channels},
          {"model_failed", r.samples_failed},
          {"with_input_noise", r.samples_with_input_noise},
          {"input_noise_method", r.input_noise_method == InputNoiseMethod::kErrorsInVariables ? "errors_in_variables"
                                                                                               : "effective_variance"},
          {"input_noise_unresolved", r.input_noise_unresolved}};
}

json classification_json(const Classification& c) {
  json ranked = json::array();
  for (const ClassMatch& m : c.ranked) {
    ranked.push_back({{"id", m.id},
                      {"mahalanobis_sq", m.mahalanobis_sq},
                      {"dims", m.dims},
                      {"informed_dims", m.informed_dims},
                      {"p_value", m.p_value},
                      {"probability", m.probability}});
  }
  return {{"id", c.id}, {"confidence", c.confidence}, {"ranked", ranked}};
}
}  // namespace

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json channel_rms_json(const std::array<ChannelReport, kNumChannels>& channels) {
  json rms = json::object();
  for (int c = 0; c < kNumChannels; ++c) {
    const ChannelReport& ch = channels[static_cast<std::size_t>(c)];
    if (ch.count == 0) continue;
    rms[kChannelColumns[static_cast<std::size_t>(c)]] = {{"rms", ch.rms},
                                                         {"rms_normalised", ch.rms_normalised},
                                                         {"count", ch.count},
                                                         {"sigma", ch.sigma},
                                                         {"noise_source", noise_source_name(ch.source)}};
  }
  return rms;
}

nlohmann::json rejected_rows_json(const FitReportInputs& in, const std::vector<RejectedSample>& model_rejected) {
  json rejected = json::array();
  for (const RejectedRow& row : in.rejected) rejected.push_back({{"line", row.line}, {"reason", row.reason}});
  for (const RejectedSample& s : model_rejected) {
    const auto i = static_cast<std::size_t>(s.index);
    const json line = i < in.sample_lines.size() ? json(in.sample_lines[i]) : json(nullptr);
    rejected.push_back({{"line", line}, {"reason", "the model cannot evaluate it: " + s.reason}});
  }
  return rejected;
}

double config_units(const FreeParameters& free, int i, double si) { return si / param_info(free.id(i)).config_to_si; }

nlohmann::json fit_report_json(const FitResult& r, const FitReportInputs& in) {
  json out;
  out["failed"] = r.failed;
  if (r.failed) out["failure"] = r.failure;
  out["config"] = in.config_path;
  out["data"] = in.data_path;
  out["params"] = params_json(r);
  json free = json::array();
  for (int i = 0; i < r.free.size(); ++i) free.push_back(r.free.path(i));
  out["free"] = free;
  out["covariance_kind"] = covariance_kind_name(r.covariance_kind);
  out["covariance_scale"] = r.covariance_scale;
  out["sandwich"] = {{"bandwidth_rows", r.sandwich_bandwidth}, {"variance_ratio", r.sandwich_ratio}};
  out["slip_correlation"] = {{"time_s", r.slip_correlation_time_s}, {"variance_ratio", r.slip_correlation_ratio}};
  out["correlation"] = matrix_json(r.posterior.correlation);
  out["information"] = information_json(r);
  out["identifiable"] = r.posterior.all_identifiable();
  out["prior_source"] = r.prior.source;
  out["rms"] = channels_json(r);
  out["chi2_per_dof"] = r.chi2_per_dof;
  out["dof"] = r.dof;
  out["residual_consistent"] = chi2_consistent(r.chi2_per_dof * r.dof, r.dof);
  out["max_equilibrium_error_N"] = r.max_equilibrium_error_N;
  out["solver"] = solver_json(r);
  out["samples"] = samples_json(r, in);
  out["data_range"] = {{"slip", {r.slip_min, r.slip_max}}, {"load_N", {r.load_min_N, r.load_max_N}}};
  out["notes"] = in.notes;
  if (in.classification != nullptr) out["classification"] = classification_json(*in.classification);
  return out;
}

}  // namespace wtim::estimator
