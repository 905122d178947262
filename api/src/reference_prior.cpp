#include "wtim/api/reference_prior.h"

#include <cmath>
#include <fstream>

#include "wtim/api/request_error.h"

namespace wtim::api {

namespace {
[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw RequestError("--reference '" + path + "': " + why);
}

Param param_of(const std::string& path, const std::string& name) {
  Param id{};
  if (!find_param(name.c_str(), &id)) refuse(path, "'" + name + "' is not a parameter of this version of wtim");
  return id;
}
}  // namespace

ReferenceFit reference_fit_from_json(const nlohmann::json& fit, const std::string& path) {
  if (!fit.is_object() || !fit.contains("free") || !fit.contains("params") || !fit.contains("correlation")) {
    refuse(path, "not the JSON of `wtim fit` (it needs free, params and correlation)");
  }
  if (fit.value("failed", false)) refuse(path, "the reference fit failed: it is no result to build on");
  ReferenceFit r;
  r.path = path;
  const nlohmann::json& free = fit["free"];
  const auto k = static_cast<Eigen::Index>(free.size());
  const nlohmann::json& corr = fit["correlation"];
  if (k == 0 || !corr.is_array() || static_cast<Eigen::Index>(corr.size()) != k) {
    refuse(path, "its correlation is not " + std::to_string(k) + " x " + std::to_string(k));
  }
  Eigen::VectorXd sd(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const std::string name = free[static_cast<std::size_t>(i)].get<std::string>();
    const Param id = param_of(path, name);
    const nlohmann::json& p = fit["params"].value(name, nlohmann::json());
    if (!p.is_object() || !p["value"].is_number() || !p["std"].is_number()) refuse(path, "'" + name + "' has no value and std");
    const double to_si = param_info(id).config_to_si;
    const double v = p["value"].get<double>() * to_si, s = p["std"].get<double>() * to_si;
    if (!std::isfinite(v) || !(s > 0.0) || !std::isfinite(s)) refuse(path, "'" + name + "' has std " + p["std"].dump());
    r.params.push_back(id);
    r.mean_si.push_back(v);
    sd[i] = s;
  }
  r.covariance_si.resize(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const nlohmann::json& row = corr[static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != k) refuse(path, "its correlation is not square");
    for (Eigen::Index j = 0; j < k; ++j) r.covariance_si(i, j) = sd[i] * row[static_cast<std::size_t>(j)].get<double>() * sd[j];
  }
  r.covariance_si = 0.5 * (r.covariance_si + r.covariance_si.transpose());
  if (Eigen::LLT<Eigen::MatrixXd>(r.covariance_si).info() != Eigen::Success) {
    refuse(path, "its covariance is not positive definite");
  }
  return r;
}

ReferenceFit read_reference_fit(const std::string& path) {
  std::ifstream in(path);
  if (!in) refuse(path, "cannot be read");
  nlohmann::json fit;
  try {
    in >> fit;
  } catch (const nlohmann::json::exception& e) {
    refuse(path, std::string("not JSON: ") + e.what());
  }
  return reference_fit_from_json(fit, path);
}

PriorFunction with_reference(const ReferenceFit& reference, PriorFunction base) {
  return [reference, base](const estimator::FreeParameters& free, const Params<double>& params) {
    estimator::Prior p = base ? base(free, params) : estimator::weak_prior(free, params);
    const int k = free.size();
    std::vector<int> in_reference(static_cast<std::size_t>(k), -1);
    bool any = false;
    for (int i = 0; i < k; ++i) {
      for (std::size_t j = 0; j < reference.params.size(); ++j) {
        if (reference.params[j] == free.id(i)) in_reference[static_cast<std::size_t>(i)] = static_cast<int>(j), any = true;
      }
    }
    if (!any) return p;
    Eigen::MatrixXd c = estimator::prior_covariance(p, k);
    for (int i = 0; i < k; ++i) {
      const int a = in_reference[static_cast<std::size_t>(i)];
      if (a < 0) continue;
      p.mean_si[static_cast<std::size_t>(i)] = reference.mean_si[static_cast<std::size_t>(a)];
      for (int j = 0; j < k; ++j) {
        const int b = in_reference[static_cast<std::size_t>(j)];
        if (b >= 0) c(i, j) = reference.covariance_si(a, b);
        else if (j != i) c(i, j) = c(j, i) = 0.0;
      }
    }
    p.covariance_si = c;
    for (int i = 0; i < k; ++i) p.std_si[static_cast<std::size_t>(i)] = std::sqrt(c(i, i));
    p.source = "reference fit " + reference.path;
    return p;
  };
}

}  // namespace wtim::api
