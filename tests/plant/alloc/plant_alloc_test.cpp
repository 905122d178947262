// step(), on_frame() and the fault injector allocate nothing once init() has
// run: 4 wheels, 100 Hz per message, noise on, faults on, through a sink of
// fixed capacity, under a global malloc / operator new hook.
#include <gtest/gtest.h>

#include <array>

#include "allocation_hook.h"
#include "plant_fixture.h"
#include "wtim/plant/fault_injector.h"

namespace wtim::plant {
namespace {

struct CountingSink : FrameSink {
  std::uint64_t frames = 0;
  std::array<drivers::CanFrame, 64> last{};
  void send(const drivers::CanFrame& frame) override { last[frames++ % last.size()] = frame; }
};

TEST(PlantAllocation, SteadyStateStepsNeverAllocate) {
  const PlantConfig c = load_plant_config(test::plant_data("sim_fjs1_4wd.toml"));
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  FaultConfig faults;
  faults.loss_pct = 5.0;
  faults.delay_ms = 2.0;
  faults.jitter_ms = 2.0;
  faults.corrupt_pct = 1.0;
  faults.flood_load = 0.5;
  faults.stall_at_s = 3.0;
  faults.stall_ms = 200.0;
  CountingSink bus;
  FaultInjector injector(faults, bus);
  const double t0 = test::kStartTime_s;
  for (int i = 0; i < 100; ++i) plant.step(t0 + 0.01 * i, injector);  // warm-up
  long allocations = -1;
  {
    const wtim::test::CountAllocations guard;
    for (int i = 100; i < 1100; ++i) {
      const double t = t0 + 0.01 * i;
      plant.step(t, injector);
      injector.poll(t);
      plant.on_frame(drivers::odrive::encode_request(1, drivers::odrive::Command::kGetIq), t, injector);
      if (i == 500) plant.reboot(2, t, 0.3);
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(bus.frames, 8000u);
  EXPECT_GT(injector.counters().stalled, 0u);
}

}  // namespace
}  // namespace wtim::plant
