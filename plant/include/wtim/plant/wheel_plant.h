// The simulated plant: one to four ODrive-driven wheels on a truth soil,
// speaking ODrive CAN Simple exactly as real controllers do.  Shared by
// `wtim-node --sim` (in-process) and `wtim-plant` (on a CAN bus, for HIL).
//
// All memory is taken in init(); step() and on_frame() do not allocate.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "wtim/drivers/can_frame.hpp"
#include "wtim/plant/cyclic_message.h"
#include "wtim/plant/frame_sink.h"
#include "wtim/plant/plant_config.h"
#include "wtim/plant/robot_inputs.h"
#include "wtim/plant/wheel_truth.h"

namespace wtim::plant {

/// Everything the plant did, so that a test can account for every frame.
struct PlantCounters {
  std::uint64_t frames_sent = 0;                   ///< cyclic + RTR replies
  std::array<std::uint64_t, kNumCyclic> cyclic{};  ///< cyclic frames sent, by message
  std::uint64_t suppressed_while_down = 0;         ///< cyclic frames not sent during a reboot
  std::uint64_t rtr_replies = 0;
  std::uint64_t rtr_unanswered = 0;     ///< RTR for a command the plant does not serve
  std::uint64_t frames_while_down = 0;  ///< requests and commands to a rebooting controller: no effect
  std::uint64_t velocity_commands = 0;  ///< Set_Input_Vel accepted (they drive lifted mode)
  std::uint64_t rejected_commands = 0;  ///< Set_Input_Vel with a wrong DLC or a non-finite value
  std::uint64_t foreign_frames = 0;     ///< frames for nodes that are not the plant's
  std::uint64_t ignored_frames = 0;     ///< our nodes, but nothing a controller acts on
  std::uint64_t truth_failures = 0;     ///< equilibrium failures (the last good contact was kept)
  std::uint64_t rejected_calls = 0;     ///< step() back in time or non-finite, reboot() out of range: ignored
  std::uint64_t reboots = 0;
};

class WheelPlant {
 public:
  /// Validates `config`, checks that every phase carries every wheel's load
  /// across the sweep, and takes all memory.  False and a message naming the
  /// key and value on failure.
  bool init(const PlantConfig& config, std::string* error);

  /// Advances the truth to `time_s` [s, same clock as frame timestamps, e.g.
  /// Unix time] and sends every frame due in (previous time, time_s], in time
  /// order.  The first call starts the run (the profile's and schedule's t = 0)
  /// and sends the frames due at that instant.
  void step(double time_s, FrameSink& sink);

  /// A frame from the bus: RTR requests get their reply (stamped `time_s`,
  /// carrying the state of the last step or cyclic frame), Set_Input_Vel sets
  /// the velocity that lifted mode follows.
  void on_frame(const drivers::CanFrame& frame, double time_s, FrameSink& sink);

  const RobotInputs& inputs() const { return inputs_; }  ///< at the last step
  /// `wheel` is the position in PlantConfig::wheels.
  const WheelTruth& truth(std::size_t wheel) const { return slots_[wheel].truth; }
  std::size_t num_wheels() const { return num_wheels_; }
  const PlantConfig& config() const { return config_; }
  const TruthPhase& phase(int index) const { return schedule_[static_cast<std::size_t>(index)]; }
  const PlantCounters& counters() const { return counters_; }
  bool started() const { return started_; }
  double start_time_s() const { return start_s_; }

  /// Lifted mode (drivetrain calibration): every wheel in the air, no soil
  /// torque, following Set_Input_Vel with a first-order lag of
  /// lifted_time_constant_s.
  void set_lifted(bool lifted);
  bool lifted() const { return lifted_; }

  /// The controller of `wheel` reboots at `time_s`: no frames for `down_s`,
  /// then its state resets (position 0) and it reports axis idle for
  /// reboot_idle_s (Iq 0) before closed loop again.
  void reboot(std::size_t wheel, double time_s, double down_s);

 private:
  struct Slot {
    PlantWheel wheel;
    CyclicSchedule schedule;
    WheelTruth truth;
    SoilContact last_good;
    double contact_t_s = -1e300;  ///< [s since start] of the last contact solve
    int contact_phase = -1;       ///< the schedule phase it was solved in
    double down_from_s = 0.0;
    double down_until_s = -1.0;
    double idle_until_s = -1.0;
    bool reset_pending = false;
    double command_motor_rev_s = 0.0;  ///< Set_Input_Vel, motor side
    bool has_truth = false;
  };

  void start(double time_s);
  bool next_due(double time_s, std::size_t* wheel, Cyclic* message) const;
  void send_cyclic(std::size_t wheel, Cyclic message, double time_s, FrameSink& sink);
  bool is_down(const Slot& slot, double time_s) const;
  void advance(std::size_t wheel, double time_s);
  void advance_on_soil(Slot& slot, double dt_s, double time_s);
  void advance_lifted(Slot& slot, double dt_s, double time_s);
  void finish_truth(Slot& slot, const SoilContact& contact);
  drivers::CanFrame encode(const Slot& slot, drivers::odrive::Command command, double time_s);
  int phase_at(double time_s) const;
  int slot_of_node(std::uint8_t node_id) const;
  void on_data_frame(const drivers::CanFrame& frame, Slot& slot);
  void update_inputs(double time_s);
  double noise(double sigma);

  PlantConfig config_;
  std::vector<TruthPhase> schedule_;
  std::array<Slot, kMaxPlantWheels> slots_{};
  std::size_t num_wheels_ = 0;
  RobotInputs inputs_;
  PlantCounters counters_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double start_s_ = 0.0;
  double last_s_ = 0.0;
  bool started_ = false;
  bool lifted_ = false;
};

}  // namespace wtim::plant
