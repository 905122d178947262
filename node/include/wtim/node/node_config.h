// The onboard node's config: one TOML file holds the model ([soil] [wheel]
// [model] [effects.*]: the estimator's start values), the estimator's tables
// ([noise] [priors] [fit] [online]) and the node's own:
//
//   [node]       free = "c,phi,K", lcm_url, sample_rate_hz, publish rates [Hz], timeouts [s]
//   [can]        interface, protocol = "odrive" | "cia402", request_iq_hz
//   [cia402]     rated_current_A, rated_torque_Nm, velocity_rad_s_per_unit, position_rad_per_unit
//   [drivetrain] torque_constant_Nm_per_A, gear_ratio, efficiency (every wheel's,
//                unless wheels.drivetrain names tables), torque_source, max_pair_skew_s
//   [drivetrains.<name>] torque_constant_Nm_per_A, gear_ratio, efficiency: one per
//                kind of drivetrain, named per wheel by wheels.drivetrain
//   [wheels]     node_ids (ODrive 0..63, CiA 402 1..127), static_load_N, position_x_m,
//                position_y_m, direction (+1, or -1 for a mirrored motor; default +1),
//                drivetrain (names of [drivetrains.*]) (arrays, one entry per wheel)
//   [channels]   wheel_state, soil_estimate, ..., command = "LCM channel name" (channel_names.h)
//   [sim]        --sim's table: not read here but by wtim::sim (sim/sim_settings.h)
//
// Everything is read with the strict ConfigReader: unknown keys, wrong types
// and out-of-range values throw ConfigError naming the key and the value.
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "wtim/config/config_reader.h"
#include "wtim/config/model_config.h"
#include "wtim/drivers/can_socket.hpp"
#include "wtim/node/channel_names.h"
#include "wtim/drivers/cia402_tpdo.hpp"
#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/estimator/free_parameters.h"
#include "wtim/estimator/noise_model.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/estimator/prior.h"

namespace wtim::node {

enum class Protocol { kOdrive, kCia402 };

struct CanSettings {
  std::string interface = "can0";
  Protocol protocol = Protocol::kOdrive;
  /// ODrive: send RTR Get_Iq to every wheel at this rate [Hz]; 0 when the
  /// drives send Iq cyclically (ODrive iq_msg_rate_ms).
  double request_iq_hz = 0.0;
  /// Frames per second each wheel's drive sends (its cyclic messages and
  /// heartbeat), so that WTIM_HEALTH can report the fraction lost on the way
  /// (CAN Simple and CiA 402 TPDOs carry no sequence number); 0: not known.
  double expected_frame_rate_hz = 0.0;
  /// The socket's receive buffer (SO_RCVBUF) [bytes]; 0: the kernel's default.
  int receive_buffer_bytes = 0;
  drivers::cia402::DecoderConfig cia402;
};

/// The CAN socket the [can] table asks for.
drivers::CanSocketOptions socket_options(const CanSettings& can);

/// Where each wheel sits in the body frame B (x forward, y left) [m]: turns a
/// vehicle velocity and yaw rate into wheel-centre velocities.
struct WheelPlacement {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct PublishRates {
  double soil_estimate_hz = 10.0;  ///< at most; a new estimate comes with each solve
  /// WTIM_TRACTION_FF by the clock at this rate, up to kMaxTractionFfHz; 0
  /// (the default): on every raw CAN sample (fast_path.h).
  double traction_ff_hz = 0.0;
  double health_hz = 2.0;
};

struct Timeouts {
  double wheel_stale_s = 0.25;     ///< watchdog: no frame of a wheel for this long
  double input_stale_s = 0.5;      ///< an LCM input channel is stale after this long
  double align_tolerance_s = 0.05; ///< a sample needs a ground speed this close in time
  /// The longest a wheel measurement is held for the ground speed of its own
  /// time (sample_aligner.h), never more than align_tolerance_s.  One period
  /// of a 50 Hz ground speed plus 10 ms of transport: the hold is latency on
  /// the estimation path, and a source that is late by more than this is
  /// better taken as it is (held) than waited for.
  double align_wait_s = 0.03;
};

inline constexpr double kMaxTractionFfHz = 1000.0;

struct FeedForwardSettings {
  double target_slip = 0.2;  ///< the slip whose torque WTIM_TRACTION_FF carries, until commanded
  double slip_from = 0.02;   ///< search range of the maximum drawbar pull, and the tabulated target slips
  double slip_to = 0.9;
  int table_loads = 9;       ///< nodes of the fast path's table in load ([node] ff_table_loads)
  int table_slips = 23;      ///< and in target slip ([node] ff_table_slips)
  /// [N] the table's load range ([node] ff_load_range_N); 0, 0: half the
  /// lightest to 1.5 times the heaviest static wheel load.
  double load_min_N = 0.0, load_max_N = 0.0;
};

/// Optional real-time settings of the CAN and fast-path threads ([node]).
/// A process that may not use them runs without, saying so once.
struct RealTimeSettings {
  bool lock_memory = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  int fifo_priority = 0;     ///< SCHED_FIFO 1..99 for both threads; 0: the default scheduler
  std::vector<int> cpus;     ///< CPU affinity of both threads; empty: any
  /// The estimation thread's nice value (0..19): it solves for milliseconds
  /// at a time, and on a core shared with the CAN and fast-path threads it
  /// must yield to them.  Raising one's own nice needs no privilege.
  int estimation_nice = 5;
};

/// A wheel's own sensor noise, from its drivetrain table (issue 16): 0 =
/// not stated, and then [noise] applies.  White per CAN sample.
struct WheelSensorNoise {
  double omega_std_rad_s = 0.0;  ///< the wheel speed's (encoder's), at the wheel
  double current_std_A = 0.0;    ///< the motor current's; the torque's follows through K_t, gear and efficiency
};

struct NodeConfig {
  std::string source;    ///< the file it came from
  std::string base_dir;  ///< relative paths in it are relative to this
  ModelConfig model;     ///< start values of the free parameters, fixed values of the rest
  estimator::FreeParameters free;
  estimator::Prior prior;
  estimator::NoiseConfig noise;
  estimator::OnlineSettings online;
  std::string soil_library_path;
  drivers::WheelConfig wheels;
  std::array<double, drivers::kMaxWheels> static_load_N{};  ///< [N] per wheel, level ground
  std::array<WheelPlacement, drivers::kMaxWheels> placement{};
  std::array<WheelSensorNoise, drivers::kMaxWheels> sensor_noise{};
  CanSettings can;
  std::string lcm_url;  ///< empty: LCM's default (udpm://239.255.76.67:7667?ttl=0)
  ChannelNames channels;  ///< [channels]: the LCM channel names, defaults of lcm_inputs/channels.h
  /// Per wheel, samples enter the estimator as block means at this rate
  /// [Hz] (see sample_averager.h); 0 pushes every sample.
  double sample_rate_hz = 10.0;
  PublishRates rates;
  Timeouts timeouts;
  FeedForwardSettings feed_forward;
  RealTimeSettings real_time;
};

/// Reads every table above from `reader` and rejects unknown keys.
NodeConfig read_node_config(const ConfigReader& reader, const std::string& base_dir);
NodeConfig load_node_config(const std::string& path);

/// What `wtim-node --check-config` prints of a config that loaded: the bus,
/// and per wheel its node id, direction, drivetrain and static load, one
/// line each, so that a person can compare it with the robot.
void describe(const NodeConfig& c, std::ostream& out);

/// The node config `--sim` uses when no --config is given: data/node/sim.toml
/// of the source tree, else of the install.
std::string default_sim_config_path();

/// `path` relative to `base_dir` unless it is absolute.
std::string resolve_path(const std::string& base_dir, const std::string& path);

}  // namespace wtim::node
