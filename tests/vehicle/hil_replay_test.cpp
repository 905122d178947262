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

#include "wtim/config/model_config.h"
#include "wtim/constants.h"
#include "wtim/node/node_config.h"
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

  // The truth is the scenario's soil file, read as the simulation reads it.
  const Params<double> truth = load_model_config(spec.soil_file).params;
  const double c_truth = truth[Param::kCohesion];
  const double phi_truth_deg = truth[Param::kFrictionAngle] * 180.0 / kPi;
  const double K_truth_m = truth[Param::kShearModulus];
  // Issue 3's accuracy goal.
  const double phi_tol_deg = 1.5, K_tol_m = 0.15 * K_truth_m, c_tol_Pa = std::max(300.0, 0.30 * c_truth);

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

}  // namespace
}  // namespace wtim::vehicle
