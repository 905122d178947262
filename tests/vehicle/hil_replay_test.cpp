// Scenario 3 of issue 7, end to end: the MuJoCo rover as the plant of the
// onboard node.  wtim-vehicle drives the rover on level FJS-1 with a
// front/rear speed split and writes its drives' ODrive frames (candump -L)
// and its other inputs (LCM log: per-wheel ground speed and wheel loads, no
// drawbar pull, no sinkage); wtim-node replays both and must land on the
// truth soil from torque, load and vehicle motion alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "text_file.h"
#include "wtim/config/model_config.h"
#include "wtim/constants.h"
#include "wtim/node/node_config.h"
#include "wtim/params.h"
#include "wtim/vehicle/vehicle_spec.h"

namespace wtim::vehicle {
namespace {

using wtim::kPi;
/// Simulated driving [s]: 15 periods of the 4 s front/rear split.
constexpr double kDurationS = 60.0;
/// From this simulated time on, every estimate must stay inside the bounds.
constexpr double kSettledFromS = 20.0;

/// One row of wtim-node --estimates-csv.
struct Estimate {
  double time_s = 0;
  double c_Pa = 0, phi_deg = 0, K_m = 0;
  int flags = 0;
};

/// Issue 3's accuracy bound around a truth, from the parameter table's
/// targets (2 sigma: phi 1.5 deg, K 15 %, c the larger of 0.3 kPa and 30 %),
/// in the CSV's units (Pa, deg, m).
double bound_c_Pa(double c_Pa) { return param_info(Param::kCohesion).accuracy.two_sigma_at(c_Pa); }
double bound_phi_deg(double phi_deg) {
  return param_info(Param::kFrictionAngle).accuracy.two_sigma_at(phi_deg * kPi / 180.0) * 180.0 / kPi;
}
double bound_K_m(double K_m) { return param_info(Param::kShearModulus).accuracy.two_sigma_at(K_m); }

int run(const std::string& command) {
  std::printf("+ %s\n", command.c_str());
  return std::system(command.c_str());
}

std::vector<Estimate> read_estimates(const std::string& path) {
  std::ifstream in(path);
  std::vector<Estimate> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    Estimate e;
    int sequence = 0, cls = 0;
    double c_std = 0, phi_std = 0, K_std = 0, confidence = 0;
    if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf,%d", &e.time_s, &sequence, &e.c_Pa, &c_std,
                    &e.phi_deg, &phi_std, &e.K_m, &K_std, &cls, &confidence, &e.flags) == 11) {
      out.push_back(e);
    }
  }
  return out;
}

TEST(RoverAsHilPlant, NodeReplayLandsOnTheTruthSoilWithoutADrawbarSensor) {
  const std::string dir = testing::TempDir() + "/rover4_hil";
  std::filesystem::remove_all(dir);
  const std::string bin = WTIM_BINARY_DIR "/bin/";
  ASSERT_EQ(run(bin + "wtim-vehicle --scenario rover4-hil --no-plots --duration " + std::to_string(kDurationS) +
                " --out " + dir + " > " + dir + ".vehicle.txt"),
            0);
  const std::string csv = dir + "/estimates.csv";
  ASSERT_EQ(run(bin + "wtim-node --config " WTIM_SOURCE_DIR "/data/vehicle/rover4-hil-node.toml --replay " + dir +
                "/bus.log --replay-lcm " + dir + "/inputs.lcmlog --lcm-url memq:// --quiet --estimates-csv " + csv +
                " > " + dir + "/node.txt 2>&1"),
            0)
      << "replay reports malformed log lines (exit 3) or fails";
  // Every frame reached the node, every speed/torque pair became a sample,
  // and nearly every block mean of them was used: the two logs' clocks and
  // the ground speed line up (a misaligned sample is not used).
  const wtim::node::NodeConfig node_config =
      wtim::node::load_node_config(WTIM_SOURCE_DIR "/data/vehicle/rover4-hil-node.toml");
  const VehicleSpec spec = load_vehicle_spec(WTIM_SOURCE_DIR "/data/vehicle/rover4-hil.toml");
  long frames = 0, samples = 0, used = 0;
  {
    std::ifstream in(dir + "/node.txt");
    for (std::string line; std::getline(in, line);) {
      const std::size_t at = line.find("CAN frames, ");
      if (line.rfind("summary:", 0) == 0 && at != std::string::npos) {
        const std::size_t start = line.rfind(';', at) + 2;
        std::sscanf(line.c_str() + start, "%ld CAN frames, %ld wheel samples, %ld used", &frames, &samples, &used);
      }
    }
  }
  long logged = 0;
  {
    std::ifstream in(dir + "/bus.log");
    for (std::string line; std::getline(in, line);) ++logged;
  }
  const double wheels = static_cast<double>(spec.wheels.size());
  const double expected_samples = wheels * spec.hil.iq_hz * kDurationS;
  const double expected_blocks = wheels * node_config.sample_rate_hz * kDurationS;
  constexpr double kUsedShare = 0.98;  // the start-up second has unusable samples
  EXPECT_EQ(frames, logged);
  EXPECT_NEAR(static_cast<double>(samples), expected_samples, wheels);
  EXPECT_GT(static_cast<double>(used), kUsedShare * expected_blocks);
  std::printf("node: %ld frames, %ld samples, %ld block means used of %.0f\n", frames, samples, used, expected_blocks);

  const std::vector<Estimate> estimates = read_estimates(csv);
  ASSERT_FALSE(estimates.empty()) << "no soil estimate in " << csv;
  // At 10 Hz, each estimate's time is its own: the CSV keeps Unix time to the us.
  for (std::size_t i = 1; i < estimates.size(); ++i) {
    ASSERT_GT(estimates[i].time_s, estimates[i - 1].time_s) << "row " << i + 1 << " of " << csv;
  }

  // The truth is the scenario's soil file, read as the simulation reads it.
  const Params<double> truth = load_model_config(spec.soil_file).params;
  const double c_truth = truth[Param::kCohesion];
  const double phi_truth_deg = truth[Param::kFrictionAngle] * 180.0 / kPi;
  const double K_truth_m = truth[Param::kShearModulus];
  const double phi_tol_deg = bound_phi_deg(phi_truth_deg), K_tol_m = bound_K_m(K_truth_m), c_tol_Pa = bound_c_Pa(c_truth);

  const Estimate& last = estimates.back();
  std::printf(
      "last estimate at %.0f s: c = %.1f Pa (truth %.1f), phi = %.2f deg (truth %.2f), K = %.2f mm "
      "(truth %.2f), flags 0x%x\n",
      last.time_s - spec.hil.epoch_s, last.c_Pa, c_truth, last.phi_deg, phi_truth_deg, last.K_m * 1e3, K_truth_m * 1e3,
      static_cast<unsigned>(last.flags));
  EXPECT_GT(last.time_s - spec.hil.epoch_s, kDurationS - 1.0);
  EXPECT_NEAR(last.phi_deg, phi_truth_deg, phi_tol_deg);
  EXPECT_NEAR(last.K_m, K_truth_m, K_tol_m);
  EXPECT_NEAR(last.c_Pa, c_truth, c_tol_Pa);

  // And it stays there: the worst error over every estimate after settling.
  double worst_c = 0, worst_phi = 0, worst_K = 0;
  int settled = 0;
  for (const Estimate& e : estimates) {
    if (e.time_s - spec.hil.epoch_s < kSettledFromS) continue;
    ++settled;
    worst_c = std::max(worst_c, std::abs(e.c_Pa - c_truth));
    worst_phi = std::max(worst_phi, std::abs(e.phi_deg - phi_truth_deg));
    worst_K = std::max(worst_K, std::abs(e.K_m - K_truth_m));
  }
  std::printf("%d estimates from %.0f s on: worst |dc| %.1f Pa, |dphi| %.2f deg, |dK| %.2f mm\n", settled,
              kSettledFromS, worst_c, worst_phi, worst_K * 1e3);
  EXPECT_GT(settled, 100);
  EXPECT_LT(worst_phi, phi_tol_deg);
  EXPECT_LT(worst_K, K_tol_m);
  EXPECT_LT(worst_c, c_tol_Pa);
}

/// Replaces the value of `key = ...` on its line in a TOML text.
void set_value(std::string* toml, const std::string& key, const std::string& value) {
  const std::size_t at = toml->find("\n" + key + " = ");
  ASSERT_NE(at, std::string::npos) << key;
  const std::size_t end = toml->find('\n', at + 1);
  toml->replace(at + 1, end - at - 1, key + " = " + value);
}

/// First simulated time [s] at which the chassis' x plus `offset_m` reaches `x_m` (trajectory.csv).
double time_at_x(const std::string& trajectory_csv, double x_m, double offset_m) {
  std::ifstream in(trajectory_csv);
  std::string line;
  std::getline(in, line);  // header: t_s,x_m,...
  while (std::getline(in, line)) {
    double t = 0, x = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf", &t, &x) == 2 && x + offset_m >= x_m) return t;
  }
  return 1e9;
}

bool inside(const Estimate& e, double c_Pa, double phi_deg, double K_m) {
  return std::abs(e.phi_deg - phi_deg) <= bound_phi_deg(phi_deg) && std::abs(e.K_m - K_m) <= bound_K_m(K_m) &&
         std::abs(e.c_Pa - c_Pa) <= bound_c_Pa(c_Pa);
}

TEST(RoverAsHilPlant, ASoilStepOnItsCourseIsDetectedAndFollowed) {
  // The same rover, and from x = 4 m on HIL scenario 2's soil B: FJS-1's
  // pressure-sinkage law (which the node holds fixed) with c 1.6 kPa, phi
  // 30 deg, K 12 mm (FJS-1: 0.8 kPa, 37.2 deg, 20 mm).  The front axle
  // reaches it ~3.6 s before the rear one.  The change must be detected
  // after the front axle is on B and not before (QUALITY_RESET: the window
  // restarted), and the estimate must end inside B's bounds.  After the
  // alarm no estimate may be flagged converged outside both soils' bounds:
  // the node holds the rear axle's samples for what they are (on FJS-1 until
  // it has travelled the wheelbase, then the window restarts) instead of
  // calling the mix of two soils under two axles converged.  Before the
  // alarm the node cannot know: those are printed.
  const std::string dir = testing::TempDir() + "/rover4_hil_step";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  constexpr double kStepX_m = 4.0, kFrontAxle_m = 0.30, kRearAxle_m = -0.20;
  constexpr double kSoilB_c_Pa = 1600.0, kSoilB_phi_deg = 30.0, kSoilB_K_m = 0.012;
  std::string soil_b = ::wtim::test::read_text_file(WTIM_SOURCE_DIR "/data/paper/table4_fjs1_wheel_a.toml");
  set_value(&soil_b, "cohesion", std::to_string(kSoilB_c_Pa));
  set_value(&soil_b, "friction_angle_deg", std::to_string(kSoilB_phi_deg));
  set_value(&soil_b, "shear_modulus", std::to_string(kSoilB_K_m));
  std::ofstream(dir + "/soil_b.toml") << soil_b;
  std::string vehicle = ::wtim::test::read_text_file(WTIM_SOURCE_DIR "/data/vehicle/rover4-hil.toml");
  set_value(&vehicle, "soil", "\"" WTIM_SOURCE_DIR "/data/paper/table4_fjs1_wheel_a.toml\"");
  vehicle += "\n[[terrain.patch]]\nsoil = \"" + dir + "/soil_b.toml\"\nx_range = [" + std::to_string(kStepX_m) +
             ", 40.0]\ny_range = [-2.0, 2.0]\n";
  std::ofstream(dir + "/rover4-hil-step.toml") << vehicle;
  const std::string bin = WTIM_BINARY_DIR "/bin/";
  ASSERT_EQ(run(bin + "wtim-vehicle --scenario rover4-hil --config " + dir + "/rover4-hil-step.toml --no-plots --duration " +
                std::to_string(kDurationS) + " --out " + dir + "/out > " + dir + "/vehicle.txt"),
            0);
  const std::string csv = dir + "/estimates.csv";
  ASSERT_EQ(run(bin + "wtim-node --config " WTIM_SOURCE_DIR "/data/vehicle/rover4-hil-node.toml --replay " + dir +
                "/out/bus.log --replay-lcm " + dir + "/out/inputs.lcmlog --lcm-url memq:// --quiet --estimates-csv " +
                csv + " > " + dir + "/node.txt 2>&1"),
            0);
  const VehicleSpec spec = load_vehicle_spec(dir + "/rover4-hil-step.toml");
  const double front_on_b_s = time_at_x(dir + "/out/trajectory.csv", kStepX_m, kFrontAxle_m);
  const double rear_on_b_s = time_at_x(dir + "/out/trajectory.csv", kStepX_m, kRearAxle_m);
  ASSERT_LT(rear_on_b_s + kSettledFromS, kDurationS) << "the rover must be on B long enough";
  const std::vector<Estimate> estimates = read_estimates(csv);
  ASSERT_FALSE(estimates.empty());
  constexpr int kReset = 16;                 // soil_estimate_t::QUALITY_RESET: the first estimate after a change
  constexpr int kConverged = 1;              // QUALITY_CONVERGED
  constexpr double kStartUp_s = 5.0;         // the node's own first estimate is a reset
  constexpr double kDetectWithin_s = 10.0;   // of the front axle's entry (issue 16, item 4)
  const Params<double> a = load_model_config(spec.soil_file).params;  // FJS-1, before the step
  std::vector<double> alarms_s;
  int converged_outside = 0, converged_outside_after_alarm = 0;
  for (const Estimate& e : estimates) {
    const double t = e.time_s - spec.hil.epoch_s;
    if ((e.flags & kReset) && t > kStartUp_s) alarms_s.push_back(t);
    if ((e.flags & kConverged) && !inside(e, a[Param::kCohesion], a[Param::kFrictionAngle] * 180.0 / kPi, a[Param::kShearModulus]) &&
        !inside(e, kSoilB_c_Pa, kSoilB_phi_deg, kSoilB_K_m)) {
      ++converged_outside;
      if (!alarms_s.empty()) ++converged_outside_after_alarm;
    }
  }
  std::printf("front axle on B at %.1f s, rear at %.1f s; resets at", front_on_b_s, rear_on_b_s);
  for (double t : alarms_s) std::printf(" %.1f", t);
  std::printf(" s; %d converged estimates outside both soils' bounds, %d of them after the alarm\n", converged_outside,
              converged_outside_after_alarm);
  ASSERT_FALSE(alarms_s.empty()) << "the change was never detected";
  EXPECT_EQ(converged_outside_after_alarm, 0);
  EXPECT_GT(alarms_s.front(), front_on_b_s) << "a false alarm on FJS-1";
  EXPECT_LT(alarms_s.front(), front_on_b_s + kDetectWithin_s);
  const Estimate& last = estimates.back();
  std::printf("last: c %.0f Pa, phi %.2f deg, K %.2f mm, flags 0x%x\n", last.c_Pa, last.phi_deg, 1e3 * last.K_m,
              static_cast<unsigned>(last.flags));
  EXPECT_TRUE(inside(last, kSoilB_c_Pa, kSoilB_phi_deg, kSoilB_K_m));
}

}  // namespace
}  // namespace wtim::vehicle
