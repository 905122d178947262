#include "wtim/api/config_priors.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "wtim/estimator/estimator_config.h"

namespace wtim::api {

std::shared_ptr<const estimator::SoilLibrary> load_prior_library(const ConfigReader& reader,
                                                                 std::vector<std::string>* notes) {
  const std::string path = estimator::read_library_path(reader);
  if (!std::ifstream(path).good()) {
    if (estimator::read_prior_class(reader)) throw ConfigError("soil library '" + path + "' cannot be opened");
    notes->push_back("no soil library at '" + path + "': no classification");
    return nullptr;
  }
  return std::make_shared<const estimator::SoilLibrary>(estimator::SoilLibrary::load(path));
}

PriorFunction read_config_priors(const ConfigReader& reader, const Params<double>& params,
                                 std::shared_ptr<const estimator::SoilLibrary> library) {
  // Every parameter, in groups of at most kMaxFreeParams (one fit's limit).
  for (int first = 0; first < kNumParams; first += estimator::kMaxFreeParams) {
    std::vector<Param> group;
    for (int i = first; i < std::min(kNumParams, first + estimator::kMaxFreeParams); ++i) {
      group.push_back(static_cast<Param>(i));
    }
    estimator::read_prior(reader, estimator::FreeParameters::of(group), params, library.get());
  }
  // The copy outlives the caller's reader; its keys were all marked above.
  auto keep = std::make_shared<const ConfigReader>(reader);
  return [keep, library](const estimator::FreeParameters& free, const Params<double>& start) {
    return estimator::read_prior(*keep, free, start, library.get());
  };
}

ModelConfig load_model_config_with_estimator_tables(const std::string& path, estimator::NoiseConfig* noise,
                                                   MeasurementLimits* limits) {
  return model_config_with_estimator_tables(ConfigReader::from_file(path), noise, limits);
}

ModelConfig model_config_with_estimator_tables(const ConfigReader& reader, estimator::NoiseConfig* noise,
                                              MeasurementLimits* limits) {
  const ModelConfig model = read_model_config(reader);
  const estimator::NoiseConfig n = estimator::read_noise_config(reader);
  if (noise != nullptr) *noise = n;
  const MeasurementLimits l = estimator::read_measurement_limits(reader);
  if (limits != nullptr) *limits = l;
  std::vector<std::string> notes;
  read_config_priors(reader, model.params, load_prior_library(reader, &notes));
  estimator::read_fit_settings(reader);
  estimator::read_online_settings(reader);
  reader.reject_unknown();
  return model;
}

MeasurementTable read_measurements_within_limits(const MeasurementSource& source, const ModelConfig& model,
                                                 const MeasurementLimits& limits) {
  const SlipDerivation slip{model.params.radius_m()};
  MeasurementTable table;
  if (source.text) {
    std::istringstream in(*source.text);
    table = parse_measurement_csv(in, source.name, slip);
  } else {
    table = read_measurement_csv(source.name, slip);
  }
  apply_limits(limits, model.params.radius_m(), source.name, &table);
  return table;
}

std::vector<estimator::FitSample> fit_samples(MeasurementTable* table, const estimator::NoiseConfig& noise,
                                              const ModelConfig& model, std::vector<int>* lines) {
  std::vector<estimator::FitSample> out;
  out.reserve(table->rows.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < table->rows.size(); ++i) {
    const Measurement& m = table->rows[i];
    try {
      out.push_back(estimator::to_fit_sample(m, noise, model.params.radius_m()));
    } catch (const std::invalid_argument& e) {
      table->rejected.push_back({m.line, e.what()});
      continue;
    }
    if (lines != nullptr) lines->push_back(m.line);
    table->rows[kept++] = m;
  }
  table->rows.resize(kept);
  return out;
}

}  // namespace wtim::api
