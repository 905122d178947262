// The emulated drives of scenario 3 make no heap allocation per step: they
// stand for motor controllers, whose cyclic messages come from fixed state.
#include <cmath>

#include <gtest/gtest.h>

#include "allocation_hook.h"
#include "wtim/vehicle/hil_drives.h"

namespace wtim::vehicle {
namespace {

struct CountingSink : plant::FrameSink {
  void send(const drivers::CanFrame&) override { ++frames; }
  long frames = 0;
};

TEST(HilDrivesAllocation, StepIsAllocationFree) {
  const VehicleSpec spec = load_vehicle_spec(WTIM_SOURCE_DIR "/data/vehicle/rover4-hil.toml");
  Simulation sim(spec);
  DriveEmulator drives(spec.hil, spec.wheels.size());
  CountingSink sink;
  constexpr double kDurationS = 3.0;
  const long steps = std::lround(kDurationS / spec.timestep_s);
  for (int k = 0; k < 200; ++k) {  // warm-up, and the schedules' start
    sim.step();
    drives.step(sim, spec.hil.epoch_s + sim.time_s(), sink);
  }
  long allocations = 0;
  const long before = sink.frames;
  {
    test::CountAllocations guard;
    for (long k = 0; k < steps; ++k) {
      sim.step();
      drives.step(sim, spec.hil.epoch_s + sim.time_s(), sink);
    }
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  // Two 100 Hz streams per wheel (encoder, Iq): more than one frame per 10 ms each.
  EXPECT_GT(sink.frames - before, std::lround(kDurationS * spec.hil.encoder_hz) * static_cast<long>(spec.wheels.size()))
      << "frames went out";
}

}  // namespace
}  // namespace wtim::vehicle
