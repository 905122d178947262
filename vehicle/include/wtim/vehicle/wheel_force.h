// The WTIM force element: for one wheel, from its state in the engine to the
// soil wrench in the world frame (Fig. 1's WTIM block plus the road module).
//
//   carrier state -> ground plane (d, N) -> soil class -> eq 1-8 -> evaluate
//   -> wrench in Sigma_0 about the wheel centre, plus a normal soil damper.
//
// The same allocation-free wtim::evaluate as onboard; this layer only chooses
// its input and handles what the quasi-static model leaves undefined (see
// docs/vehicle.md: counter-spin, standstill, airborne, deep sinkage, damping).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "wtim/evaluator.h"
#include "wtim/frames.h"
#include "wtim/vehicle/terrain.h"

namespace wtim::vehicle {

/// One soil class of the map: the model and its normal damper, tuned at init.
struct SoilClass {
  std::string name;
  Params<double> params;
  ModelOptions options;
  double static_load_N = 0.0;        ///< nominal wheel load the damper is tuned for
  double static_sinkage_m = 0.0;     ///< equilibrium sinkage at that load, slip 0
  double normal_stiffness_N_m = 0.0; ///< dF_z/dh there
  double normal_damping_N_s_m = 0.0; ///< c = 2 zeta sqrt(k m), m = W / g
};

/// Solves the single-wheel equilibrium at `static_load_N` and sets the damper
/// for damping ratio `damping_ratio`.  Throws std::runtime_error (init only).
SoilClass make_soil_class(std::string name, const Params<double>& params, const ModelOptions& options,
                          double static_load_N, double damping_ratio, double gravity_m_s2);

struct WheelForceSettings {
  /// Below this contact speed max(|v_x|, |v_y|, r |omega_y|) the in-plane
  /// wrench is blended to zero: the quasi-static model has a Coulomb-like jump
  /// at rest (front-only contact gives motion resistance even at v = 0).
  double standstill_speed_m_s = 0.01;
  /// The deepest section sinkage fed to the model is held at this fraction of
  /// the radius (the model ends at theta_f = 90 deg).
  double max_sinkage_fraction = 0.9;
};

/// Why a wheel's input was changed or its wrench limited.  Counted per wheel.
enum class WheelEvent : std::uint8_t {
  kAirborne = 0,         ///< no point of the rim below the ground: zero wrench
  kCounterSpinSpin,      ///< spin against the travel, r|w| >= |v_x|: v_x held at 0 (slip 1)
  kCounterSpinSlide,     ///< spin against the travel, r|w| < |v_x|: spin held at 0 (slip -1)
  kSinkageClamped,       ///< deeper than max_sinkage_fraction r: d raised to it
  kStandstillBlend,      ///< in-plane wrench blended toward zero near rest
  kDamperLimited,        ///< the damper would pull the wheel into the soil: net normal force 0
  kEvaluatorFailed,      ///< evaluate() returned an error: zero wrench
  kCount
};
constexpr int kNumWheelEvents = static_cast<int>(WheelEvent::kCount);
const char* wheel_event_name(WheelEvent e);

/// What the engine knows about one wheel, all in Sigma_0.
struct WheelKinematics {
  Eigen::Matrix3d R_01 = Eigen::Matrix3d::Identity();  ///< carrier (axle = y1)
  Eigen::Vector3d p_centre_0_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_centre_0_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d Omega_carrier_0_rad_s = Eigen::Vector3d::Zero();
  double spin_rad_s = 0.0;  ///< wheel relative to carrier, about y1
};

struct WheelResult {
  Eigen::Vector3d force_0_N = Eigen::Vector3d::Zero();    ///< soil on wheel, Sigma_0, incl. damper
  Eigen::Vector3d moment_0_Nm = Eigen::Vector3d::Zero();  ///< about the wheel centre, Sigma_0
  WheelOutput<double> model;      ///< the evaluator's output (Sigma_2)
  ContactState<double> state;     ///< what was evaluated
  GroundContact contact;
  double damper_N = 0.0;          ///< normal damper force along N
  Status status;
  std::uint8_t soil_class = 0;
  std::uint32_t events = 0;       ///< bit i set: WheelEvent i happened
  bool has(WheelEvent e) const { return (events >> static_cast<int>(e)) & 1u; }
};

/// The road module: terrain and soil map, and the soil table they index.
struct Road {
  const Heightfield* terrain = nullptr;
  const SoilMap* soil_map = nullptr;
  const SoilClass* soils = nullptr;
  int num_soils = 0;
};

/// The soil wrench on one wheel.  Allocation-free; never NaN.
void wheel_wrench(const Road& road, const WheelForceSettings& settings, const WheelKinematics& k,
                  WheelResult* out);

}  // namespace wtim::vehicle
