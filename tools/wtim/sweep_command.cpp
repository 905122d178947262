// wtim sweep: the model over loads x slips x slip angles, as CSV; with
// --as-measurements, as the measurement CSV that `fit` and `diagnose` read.
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "cli_values.h"
#include "commands.h"
#include "wtim/api/config_priors.h"
#include "wtim/config/model_config.h"
#include "wtim/equilibrium.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/io/wheel_record.h"
#include "wtim/measurement.h"

namespace wtim::cli {

namespace {
struct SweepFlags {
  std::string config, loads = "", slips = "", angles = "0";
  bool as_measurements = false;
  double drawbar_sigma_N = 0.0, lateral_sigma_N = 0.0, torque_sigma_Nm = 0.0, sinkage_sigma_m = 0.0;
  unsigned seed = 1;
  std::string channels = "drawbar,lateral,torque,sinkage";
};

/// --channels: which measured channels the synthetic CSV carries.
std::array<bool, kNumChannels> parse_channels(const std::string& text) {
  static const std::array<const char*, kNumChannels> names = {"drawbar", "lateral", "torque", "sinkage"};
  std::array<bool, kNumChannels> on{};
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    bool known = false;
    for (int c = 0; c < kNumChannels; ++c) {
      if (item == names[c]) on[c] = known = true;
    }
    if (!known)
      throw CLI::ValidationError("--channels", "'" + item + "' is not one of drawbar, lateral, torque, sinkage");
  }
  return on;
}

struct SweepPoint {
  double load_N, slip, slip_angle_deg;
  WheelOutput<double> out;
  Status status;
};

constexpr double kMaxSweepRows = 1e6;  ///< about 200 MB of CSV

std::vector<SweepPoint> run_points(const ModelConfig& cfg, const SweepFlags& f) {
  std::vector<SweepPoint> points;
  const auto loads = parse_list("--load", f.loads);
  const auto slips = parse_range("--slip", f.slips);
  const auto angles = parse_list("--slip-angle", f.angles);
  // Each axis is capped; so is their product (1e5 x 1e5 x 1e5 rows ran unbounded).
  const double rows = static_cast<double>(loads.size()) * static_cast<double>(slips.size()) * angles.size();
  if (rows > kMaxSweepRows) {
    throw CLI::ValidationError("--load x --slip x --slip-angle", fmt::format("{} x {} x {} = {:.0f} rows, more than {}",
                                                                             loads.size(), slips.size(), angles.size(),
                                                                             rows, kMaxSweepRows));
  }
  for (double load : loads) {
    for (double angle : angles) {
      for (double slip : slips) {
        EquilibriumResult eq;
        const Status st = solve_equilibrium(cfg.params, cfg.options, load, slip, angle * kDegToRad, {}, &eq);
        points.push_back({load, slip, angle, eq.output, st});
      }
    }
  }
  return points;
}

void print_records(const std::vector<SweepPoint>& points) {
  // The record's own slip would repeat the input's (pandas read it as slip.1).
  std::cout << "slip,slip_angle_deg,load_N," << wheel_record_csv_header(SlipField::kOmit) << "\n";
  for (const SweepPoint& p : points) {
    std::cout << p.slip << "," << p.slip_angle_deg << "," << p.load_N << "," << wheel_record_csv_row(p.out, p.status, SlipField::kOmit)
              << "\n";
  }
}

/// Seeded Gaussian noise of stated sigma; the sigma goes into the *_std columns.
void print_measurements(const std::vector<SweepPoint>& points, const SweepFlags& f, const ModelConfig& cfg) {
  std::mt19937_64 rng(f.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::array<double, kNumChannels> sigma = {f.drawbar_sigma_N, f.lateral_sigma_N, f.torque_sigma_Nm,
                                                  f.sinkage_sigma_m};
  const std::array<bool, kNumChannels> wanted = parse_channels(f.channels);
  std::vector<Measurement> rows;
  int skipped = 0;
  for (const SweepPoint& p : points) {
    if (!p.status.ok()) {
      ++skipped;
      continue;
    }
    Measurement m;
    m.slip = p.slip;
    m.slip_angle_rad = p.slip_angle_deg * kDegToRad;
    m.load_N = p.load_N;
    const ContactState<double> s = single_wheel_state(cfg.params.radius_m(), p.out.sinkage_m, p.slip, m.slip_angle_rad,
                                                      cfg.options.slip_definition);
    // What the sensors see, including measurement-model effects such as drivetrain friction.
    const ChannelPrediction<double> seen =
        predict_channels(cfg.params, cfg.options, p.out, s.angular_velocity_rad_s.y());
    const std::array<double, kNumChannels> truth = {seen.drawbar_N, seen.lateral_N, seen.torque_Nm, seen.sinkage_m};
    for (int c = 0; c < kNumChannels; ++c) {
      if (!wanted[c]) continue;
      m.value[c] = truth[c] + sigma[c] * gauss(rng);
      if (sigma[c] > 0.0) m.sigma[c] = sigma[c];
    }
    m.omega_rad_s = s.angular_velocity_rad_s.y();
    m.ground_speed_m_s = s.velocity_m_s.x();
    rows.push_back(m);
  }
  write_measurement_csv(std::cout, rows);
  if (skipped > 0) std::cerr << "wtim sweep: " << skipped << " points failed and were not written\n";
}
}  // namespace

void add_sweep_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("sweep", "Evaluate loads x slips x slip angles, print CSV");
  auto f = std::make_shared<SweepFlags>();
  cmd->add_option("--config", f->config, "model config (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--load", f->loads, "wheel loads N1,N2,... [N]")->required();
  cmd->add_option("--slip", f->slips, "slip range FROM:TO:STEP")->required();
  cmd->add_option("--slip-angle", f->angles, "slip angles D1,D2,... [deg]")->capture_default_str();
  cmd->add_flag("--as-measurements", f->as_measurements, "write the measurement CSV of `wtim fit`");
  cmd->add_option("--drawbar-sigma", f->drawbar_sigma_N, "with --as-measurements: noise sigma [N]")->check(non_negative_finite_number());
  cmd->add_option("--lateral-sigma", f->lateral_sigma_N, "with --as-measurements: noise sigma [N]")->check(non_negative_finite_number());
  cmd->add_option("--torque-sigma", f->torque_sigma_Nm, "with --as-measurements: noise sigma [N m]")->check(non_negative_finite_number());
  cmd->add_option("--sinkage-sigma", f->sinkage_sigma_m, "with --as-measurements: noise sigma [m]")->check(non_negative_finite_number());
  cmd->add_option("--seed", f->seed, "noise seed")->capture_default_str();
  cmd->add_option("--channels", f->channels,
                  "with --as-measurements: channels to write (a channel without a sigma is noise-free)")
      ->capture_default_str();
  cmd->callback([f, exit_code] {
    for (double s : {f->drawbar_sigma_N, f->lateral_sigma_N, f->torque_sigma_Nm, f->sinkage_sigma_m}) {
      if (!(s >= 0.0)) throw CLI::ValidationError("--*-sigma", "noise sigma must be >= 0");
    }
    const ModelConfig cfg = api::load_model_config_with_estimator_tables(f->config);
    const std::vector<SweepPoint> points = run_points(cfg, *f);
    if (f->as_measurements) {
      print_measurements(points, *f, cfg);
    } else {
      print_records(points);
    }
    bool all_ok = true;
    for (const SweepPoint& p : points) all_ok = all_ok && p.status.ok();
    *exit_code = all_ok ? 0 : 2;
  });
}

}  // namespace wtim::cli
