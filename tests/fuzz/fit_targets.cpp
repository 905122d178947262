// The targets that run a whole solve on outside input (issue 14): the
// measurement CSV into `wtim fit`'s batch fit, and plate or shear CSVs into
// `wtim soil-tests`' fits.  Their promise is the tools' rule: a result is
// finite and inside its physical bounds, or it is reported as failed (an
// exception naming the reason, `failed`, or an entry in `errors`).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_targets.hpp"
#include "promise.hpp"
#include "wtim/config/model_config.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/io/measurement_limits.h"
#include "wtim/lab/soil_test_report.h"

namespace wtim::fuzz {
namespace {

/// The cap: a whole fit per input stays in milliseconds.
constexpr std::size_t kMaxFitRows = 32;
/// Iterations of the fuzzed fit: enough to move, few enough for many inputs.
constexpr int kFitIterations = 30;

const ModelConfig& fjs1() {
  // Paper Table III with wheel A, the config the tools' tests use.
  static const ModelConfig c = load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml");
  return c;
}

bool inside_bounds(const Params<double>& p, const estimator::FreeParameters& free) {
  for (int i = 0; i < free.size(); ++i) {
    const double v = p[free.id(i)];
    if (!(std::isfinite(v) && param_info(free.id(i)).bounds.contains(v))) return false;
  }
  return true;
}

bool finite_estimate(const lab::ParamEstimate& e) {
  return (!e.value || std::isfinite(*e.value)) && (!e.std || (std::isfinite(*e.std) && *e.std >= 0.0));
}

}  // namespace

// Bytes -> measurement CSV -> [limits] -> at most 32 samples -> batch fit of
// c, phi, K.  Either FitError (named), or `failed` with a reason, or every
// value finite inside its bounds with finite, non-negative sigma.
int whole_fit(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const ModelConfig& model = fjs1();
  MeasurementTable table;
  try {
    table = parse_measurement_csv(in, "fuzz.csv", SlipDerivation{model.params.radius_m()});
  } catch (const std::runtime_error&) {
    return 0;  // a header the reader names
  }
  apply_limits(MeasurementLimits{}, model.params.radius_m(), "fuzz.csv", &table);
  estimator::FitInput input;
  input.model = model;
  input.free = estimator::FreeParameters::parse("c,phi,K");
  input.prior = estimator::weak_prior(input.free, input.model.params);
  for (const Measurement& m : table.rows) {
    if (input.samples.size() == kMaxFitRows) break;
    input.samples.push_back(estimator::to_fit_sample(m));
  }
  estimator::BatchFitSettings settings;
  settings.budget.max_iterations = kFitIterations;
  settings.multi_start = false;
  try {
    const estimator::FitResult r = estimator::fit_batch(std::move(input), settings);
    if (r.failed) {
      WTIM_FUZZ_REQUIRE(!r.failure.empty());
      return 0;
    }
    WTIM_FUZZ_REQUIRE(inside_bounds(r.params, r.free));
    for (double s : r.posterior.std_si) WTIM_FUZZ_REQUIRE(std::isfinite(s) && s >= 0.0);
    WTIM_FUZZ_REQUIRE(std::isfinite(r.chi2_per_dof));
  } catch (const estimator::FitError& e) {
    WTIM_FUZZ_REQUIRE(std::string(e.what()).size() > 0);
  }
  return 0;
}

// Bytes -> plate CSV (first byte even) or shear CSV (odd) -> the soil-test
// fit.  A result is finite, and either plausible or listed in `errors`.
int soil_tests(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  lab::SoilTestReport report;
  try {
    if ((data[0] & 1u) == 0) {
      report.plate_data = lab::parse_plate_csv(in, "plates.csv");
      report.plate = lab::fit_plate_sinkage(report.plate_data->rows);
    } else {
      report.shear_data = lab::parse_shear_csv(in, "shear.csv");
      report.shear = lab::fit_shear_test(report.shear_data->rows, ShearLaw::kJanosi);
    }
  } catch (const std::invalid_argument&) {
    return 0;  // too few readings, named
  } catch (const std::runtime_error&) {
    return 0;  // a header the reader names
  }
  for (const lab::ParamEstimate& e : lab::determined_params(report)) WTIM_FUZZ_REQUIRE(finite_estimate(e));
  const std::vector<std::string> why = lab::implausible_results(report);
  if (!why.empty()) return 0;  // reported as no result: exit 2, no --toml
  for (const lab::ParamEstimate& e : lab::determined_params(report)) {
    if (!e.value) continue;
    const ParamInfo& info = param_info(e.id);
    WTIM_FUZZ_REQUIRE(info.bounds.contains(*e.value * info.config_to_si));
  }
  return 0;
}

}  // namespace wtim::fuzz
