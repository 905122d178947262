#include "lcm_inputs.h"

#include "wtim/lcm_inputs/channels.h"
#include "wtim/sim/plant_messages.h"

namespace wtim::plant_tool {

namespace {
void count(int status, std::uint64_t* ok, std::uint64_t* failures) { ++(status == 0 ? *ok : *failures); }
}  // namespace

void publish_inputs(lcm::LCM& lcm, const plant::RobotInputs& in, const plant::PlantConfig& config, PublishCounters* k) {
  const sim::PlantMessages m = sim::plant_messages(in, config);
  count(lcm.publish(channel::kGroundSpeed, &m.ground_speed), &k->ground_speed, &k->failures);
  for (const drawbar_t& d : m.drawbar) count(lcm.publish(channel::kDrawbar, &d), &k->drawbar, &k->failures);
  for (const sinkage_t& s : m.sinkage) count(lcm.publish(channel::kSinkage, &s), &k->sinkage, &k->failures);
}

}  // namespace wtim::plant_tool
