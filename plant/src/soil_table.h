// Reads a [soil] table onto a model: the soil of a truth phase, from another
// wtim config's [soil] or from an inline table of the schedule.
#pragma once

#include <string>

#include "wtim/config/config_reader.h"
#include "wtim/config/model_config.h"

namespace wtim::plant::detail {

/// `model` with every soil.* parameter replaced by the keys of `table` (e.g.
/// "soil" or "plant.schedule.clay.soil"), missing ones 0 as in
/// read_model_config.  Throws ConfigError naming a key that is not a soil
/// parameter, or the parameter the model's options need but the table lacks.
ModelConfig with_soil_table(const ModelConfig& model, const ConfigReader& reader, const std::string& table);

}  // namespace wtim::plant::detail
