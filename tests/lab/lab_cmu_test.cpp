// The lab end to end on real measurements (CMU K10-mini smooth wheel):
// compare, fit, error by regime, ranking and JSON, without crashes; the rows
// the model cannot answer (sinkage beyond the radius, load it cannot carry)
// get statuses.  Skips when the shared data is absent, unless
// WTIM_REQUIRE_SHARED_DATA=1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "wtim/estimator/joint_fit.h"
#include "wtim/estimator/joint_fit_report.h"
#include "wtim/lab/diagnose.h"
#include "wtim/lab/report_json.h"

namespace wtim::lab {
namespace {

const std::string kData = std::string(WTIM_SHARED_DATA_DIR) + "/cmu-k10mini-smooth/measurements.csv";
const std::string kConfig = std::string(WTIM_SOURCE_DIR) + "/lab/examples/cmu_k10mini_smooth.toml";

bool data_required() {
  const char* v = std::getenv("WTIM_REQUIRE_SHARED_DATA");
  return v && std::string(v) == "1";
}

std::vector<estimator::FitSample> load_samples() {
  std::vector<estimator::FitSample> out;
  for (const Measurement& m : read_measurement_csv(kData).rows) out.push_back(estimator::to_fit_sample(m));
  return out;
}

#define SKIP_WITHOUT_DATA()                                                                                 \
  do {                                                                                                      \
    if (!std::filesystem::exists(kData)) {                                                                  \
      if (data_required()) FAIL() << "WTIM_REQUIRE_SHARED_DATA=1 but " << kData << " is missing";           \
      GTEST_SKIP() << "shared CMU data absent at " << kData << " (set WTIM_REQUIRE_SHARED_DATA=1 to fail)"; \
    }                                                                                                       \
  } while (0)

TEST(CmuData, CompareRunsWithStatusesAndFiniteErrors) {
  SKIP_WITHOUT_DATA();
  const ModelConfig model = load_model_config(kConfig);
  std::vector<estimator::FitSample> s = load_samples();
  ASSERT_GT(s.size(), 150u);
  resolve_sigmas_without_fit({}, &s);
  const ResidualAnalysis a = analyse_residuals(s, evaluate_samples(model, s), model.params.radius_m());
  EXPECT_GT(a.data_flags.at("measured_sinkage_beyond_radius"), 0);  // the README: up to 0.077 m > r
  EXPECT_GT(a.data_flags.at("locked_wheel"), 0);
  EXPECT_GT(a.evaluated, static_cast<int>(s.size()) / 2);
  int total = 0;
  for (const auto& [name, n] : a.statuses) total += n;
  EXPECT_EQ(total, a.samples);
  for (std::size_t c : {0u, 1u, 3u}) EXPECT_TRUE(std::isfinite(a.overall[c].rms)) << kChannelColumns[c];
  EXPECT_EQ(a.overall[static_cast<std::size_t>(Channel::kTorque)].count, 0);  // no torque in this file
  const nlohmann::json j = analysis_json(a);
  EXPECT_TRUE(j["rms"]["torque_Nm"].is_null());
  EXPECT_EQ(j["by_regime"]["direction"].size(), 2u);
  std::cout << j["statuses"].dump() << " rms " << j["rms"].dump() << " r2 " << j["r2"].dump() << "\n";
}

TEST(CmuData, DiagnoseRunsEndToEnd) {
  SKIP_WITHOUT_DATA();
  DiagnoseSettings st;
  st.folds = 3;
  st.candidates = {"slip_sinkage", "sidewalls", "front_bulldozing", "trench_bulldozing"};
  const DiagnoseResult r = diagnose(load_model_config(kConfig), {}, load_samples(), st);
  const nlohmann::json j = diagnose_json(r);
  EXPECT_TRUE(j["baseline"]["rms"]["drawbar_N"].is_number());
  EXPECT_EQ(j["candidates"].size(), 4u);
  // The soil-flow term is what the high slip angles lack: its fit lowers the
  // lateral error there (the last slip-angle bin, 47.5-90 deg) below the baseline's.
  const auto trench = std::find_if(r.candidates.begin(), r.candidates.end(),
                                   [](const ModelScore& c) { return c.effect == "trench_bulldozing"; });
  ASSERT_TRUE(trench != r.candidates.end() && trench->ok);
  const auto lateral_at_high_angle = [&](const ModelConfig& m) {
    const ResidualAnalysis a = analyse_residuals(r.samples_used, evaluate_samples(m, r.samples_used));
    return a.by_slip_angle.back().channels[static_cast<std::size_t>(Channel::kLateral)].rms;
  };
  const double before = lateral_at_high_angle(r.baseline.model), after = lateral_at_high_angle(trench->model);
  EXPECT_LT(after, 0.9 * before) << "lateral RMS at 47.5-90 deg: baseline " << before << " N, trench " << after << " N";
  std::cout << "lateral RMS at 47.5-90 deg: baseline " << before << " N, with trench_bulldozing " << after << " N\n";
  for (const auto& c : j["candidates"]) EXPECT_TRUE(c.contains("cv_rms") && c.contains("cv_score")) << c.dump();
  EXPECT_TRUE(j["after"]["rms"]["lateral_N"].is_number());
  std::cout << "verdict: " << r.verdict << "\nbaseline rms " << j["baseline"]["rms"].dump() << "\nafter rms "
            << j["after"]["rms"].dump() << "\nstatuses " << j["baseline"]["statuses"].dump() << "\n";
}

}  // namespace
}  // namespace wtim::lab

namespace wtim::lab {
namespace {

// Issue 15, item 3, on real data: the CMU rows split by repeat (trial 1
// against trials 2-3, the same design points on the same sand) and fitted
// jointly with the soil shared.  The model misfits these data (chi2/dof
// about 10), so the agreement test must scale by the alone fits' chi2/dof:
// unscaled, its delta chi2 of about 35 on 3 dof would call the repeats of one
// sandbox disagreeing (p ~ 1e-7).
/// The `trial` column by file line (the reader ignores it: it is a repeat
/// index, not a measurement).
std::map<int, int> trial_by_line() {
  std::ifstream in(kData);
  std::string header, row;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream h(header);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  const auto column = std::find(names.begin(), names.end(), "trial") - names.begin();
  std::map<int, int> out;
  for (int line = 2; std::getline(in, row); ++line) {
    std::stringstream r(row);
    std::string cell;
    for (long i = 0; i <= column && std::getline(r, cell, ','); ++i) {
    }
    out[line] = std::stoi(cell);
  }
  return out;
}

TEST(CmuData, RepeatsOfTheSameRunsAgreeOnTheSoil) {
  SKIP_WITHOUT_DATA();
  const std::map<int, int> trial = trial_by_line();
  const ModelConfig model = load_model_config(kConfig);
  estimator::JointFitInput in;
  for (int half = 0; half < 2; ++half) {
    estimator::FitInput d;
    d.model = model;
    d.free = estimator::FreeParameters::parse("c,phi,K");
    d.prior = estimator::weak_prior(d.free, model.params);
    for (const Measurement& m : read_measurement_csv(kData).rows) {
      const bool first_trial = trial.at(m.line) == 1;
      if (first_trial == (half == 0)) d.samples.push_back(estimator::to_fit_sample(m));
    }
    in.datasets.push_back(d);
  }
  ASSERT_GT(in.datasets[1].samples.size(), 30u);
  in.shared = in.datasets[0].free;
  const estimator::JointFitResult r = estimator::fit_joint(in);
  ASSERT_FALSE(r.failed) << r.failure;
  ASSERT_TRUE(r.agreement.tested) << r.agreement.untested_reason;
  EXPECT_GT(r.agreement.scale, 3.0);
  EXPECT_TRUE(r.agreement.agree()) << estimator::agreement_verdict(r.agreement);
  EXPECT_EQ(r.covariance_kind, estimator::CovarianceKind::kResidualScaled);
  for (const estimator::JointParam& p : r.params) {
    EXPECT_TRUE(std::isfinite(p.value_si) && p.std_si > 0.0) << param_info(p.id).path;
  }
  std::cout << estimator::agreement_verdict(r.agreement) << ", delta chi2 " << r.agreement.delta_chi2 << " / scale "
            << r.agreement.scale << "\n";
}

}  // namespace
}  // namespace wtim::lab
