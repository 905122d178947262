// The counter summary wtim-plant prints at exit, as one JSON object.
#pragma once

#include <nlohmann/json.hpp>

#include "bus_sink.h"
#include "lcm_inputs.h"
#include "run_loop.h"

namespace wtim::plant_tool {

nlohmann::json summary(const plant::WheelPlant& plant, const plant::FaultInjector& injector, const BusSink& bus,
                       const drivers::FdTransport* can, const PublishCounters& published, const RunResult& run);

}  // namespace wtim::plant_tool
