#include "wtim/api/compare_job.h"

namespace wtim::api {

CompareJob run_compare_job(const ConfigReader& reader, const MeasurementSource& data) {
  CompareJob job;
  estimator::NoiseConfig noise;
  MeasurementLimits limits;
  job.model = model_config_with_estimator_tables(reader, &noise, &limits);  // [priors] etc. checked
  MeasurementTable table = read_measurements_within_limits(data, job.model, limits);
  job.samples = fit_samples(&table, noise, job.model, &job.lines);
  job.rejected = std::move(table.rejected);
  if (job.samples.empty()) return job;
  lab::resolve_sigmas_without_fit(noise, &job.samples);
  job.eval = lab::evaluate_samples(job.model, job.samples);
  job.analysis = lab::analyse_residuals(job.samples, job.eval, job.model.params.radius_m());
  return job;
}

}  // namespace wtim::api
