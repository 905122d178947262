// The spread of plate fits between trials (lab/plate_trial_spread.h): what
// a wheel fit's pressure-sinkage prior is taken from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "wtim/lab/plate_sinkage_fit.h"
#include "wtim/lab/plate_trial_spread.h"
#include "wtim/lab/soil_test_data.h"

namespace wtim::lab {
namespace {

constexpr double kKc = 1370.0, kKphi = 814000.0, kN = 1.0;  // FJS-1-like (Table III)
const std::vector<double> kWidths_m = {0.03, 0.04, 0.05};
constexpr int kTrialsPerWidth = 3;
constexpr double kReadingNoise_Pa = 20.0;

/// Three trials of each width; each trial's k_phi scaled by (1 + spread * g).
std::vector<PlateReading> trials(double spread, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<PlateReading> out;
  for (double b : kWidths_m) {
    for (int t = 0; t < kTrialsPerWidth; ++t) {
      const double k_phi = kKphi * (1.0 + spread * g(rng));
      for (double z = 0.005; z <= 0.0501; z += 0.005) {
        PlateReading r;
        r.test = "b" + std::to_string(b) + "_" + std::to_string(t);
        r.plate_width_m = b;
        r.sinkage_m = z;
        r.pressure_Pa = (kKc / b + k_phi) * std::pow(z, kN) + kReadingNoise_Pa * g(rng);
        out.push_back(r);
      }
    }
  }
  return out;
}

TEST(PlateTrialSpread, TheSpreadScalesWithTheVariationBetweenTrials) {
  // k_phi varying between trials by 10 % and by 20 % (the same draws): the
  // spread of one-trial-per-width fits follows, in proportion (the reading
  // noise is small beside either).
  std::string why;
  const std::optional<PlateTrialSpread> ten = plate_trial_spread(trials(0.1, 7), &why);
  ASSERT_TRUE(ten) << why;
  const std::optional<PlateTrialSpread> twenty = plate_trial_spread(trials(0.2, 7), &why);
  ASSERT_TRUE(twenty) << why;
  EXPECT_EQ(twenty->trials, 9);
  EXPECT_EQ(twenty->widths, 3);
  EXPECT_EQ(twenty->combinations, 27);
  EXPECT_EQ(twenty->failed, 0);
  constexpr double kProportionLow = 1.7, kProportionHigh = 2.3;  // 2, to first order in the variation
  EXPECT_GT(twenty->k_phi_std / ten->k_phi_std, kProportionLow);
  EXPECT_LT(twenty->k_phi_std / ten->k_phi_std, kProportionHigh);
  EXPECT_GT(twenty->k_phi_std, 0.05 * kKphi);
}

TEST(PlateTrialSpread, ACombinationOutsideThePhysicalBoundsIsNoResult) {
  // One trial of the narrowest plate reads 2000x too stiff (a unit slip in
  // its log): every combination with it fits k_phi beyond the parameter
  // table's bound of 1e9, and the whole run's own check refuses each.
  constexpr double kAbsurd = 2000.0;
  std::vector<PlateReading> rs = trials(0.1, 7);
  const std::string bad = rs.front().test;
  for (PlateReading& r : rs) {
    if (r.test == bad) r.pressure_Pa *= kAbsurd;
  }
  std::string why;
  const std::optional<PlateTrialSpread> s = plate_trial_spread(rs, &why);
  ASSERT_TRUE(s) << why;
  const int with_bad = kTrialsPerWidth * kTrialsPerWidth;  // the bad trial, then any one of each other width
  EXPECT_EQ(s->failed, with_bad);
  EXPECT_EQ(s->combinations, 27 - with_bad);
  EXPECT_LT(s->k_phi_mean, 2.0 * kKphi) << "only the combinations without the bad trial";
}

TEST(PlateTrialSpread, IdenticalTrialsSpreadOnlyByTheirReadingNoise) {
  // No variation between trials: each combination sees a third of the
  // readings, so its own sigma is sqrt(3) times the pooled fit's, and the
  // combinations (which share trials) spread by no more than that.
  const std::vector<PlateReading> rs = trials(0.0, 7);
  const PlateSinkageFit pooled = fit_plate_sinkage(rs);
  std::string why;
  const std::optional<PlateTrialSpread> s = plate_trial_spread(rs, &why);
  ASSERT_TRUE(s) << why;
  const double combination_sigma = std::sqrt(static_cast<double>(kTrialsPerWidth));
  constexpr double kSampling = 2.0;  // 27 combinations, 9 trials: a standard deviation known to a factor of ~1.5
  EXPECT_LT(s->k_phi_std, kSampling * combination_sigma * *pooled.k_phi.std);
  EXPECT_LT(s->n_std, kSampling * combination_sigma * *pooled.n.std);
  const std::optional<PlateTrialSpread> varied = plate_trial_spread(trials(0.2, 7), &why);
  ASSERT_TRUE(varied) << why;
  EXPECT_LT(s->k_phi_std, 0.2 * varied->k_phi_std);
}

std::string refusal(std::vector<PlateReading> rs) {
  std::string why;
  EXPECT_FALSE(plate_trial_spread(rs, &why));
  return why;
}

TEST(PlateTrialSpread, DataThatCannotShowASpreadSayWhy) {
  const std::vector<PlateReading> all = trials(0.2, 7);
  std::vector<PlateReading> one_width, one_trial, unnamed = all, mixed = all;
  for (const PlateReading& r : all) {
    if (r.plate_width_m == kWidths_m[0]) one_width.push_back(r);
    if (r.plate_width_m != kWidths_m[1] || r.test.back() == '0') one_trial.push_back(r);
  }
  EXPECT_NE(refusal(one_width).find("one plate width"), std::string::npos);
  EXPECT_NE(refusal(one_trial).find("has 1 trial"), std::string::npos) << refusal(one_trial);
  unnamed[5].test.clear();
  unnamed[5].line = 7;
  EXPECT_NE(refusal(unnamed).find("line 7"), std::string::npos);
  mixed[0].plate_width_m = kWidths_m[2];
  EXPECT_NE(refusal(mixed).find("one trial is one plate"), std::string::npos);
}

// ---- the real plates (../shared/data/cmu-sandbox-plates) -------------------

const std::string kPlates = std::string(WTIM_SHARED_DATA_DIR) + "/cmu-sandbox-plates/measurements.csv";

bool data_required() {
  const char* v = std::getenv("WTIM_REQUIRE_SHARED_DATA");
  return v != nullptr && std::string(v) == "1";
}

std::vector<PlateReading> box(const std::vector<PlateReading>& rs, const std::string& name) {
  std::vector<PlateReading> out;
  for (const PlateReading& r : rs) {
    if (r.test.rfind(name + "_", 0) == 0) out.push_back(r);
  }
  return out;
}

TEST(PlateTrialSpread, TheCmuPlatesDifferMoreBetweenTrialsThanWithinAFitAndTheTwoBoxesAgree) {
  if (!std::filesystem::exists(kPlates)) {
    if (data_required()) FAIL() << "WTIM_REQUIRE_SHARED_DATA=1 but " << kPlates << " is missing";
    GTEST_SKIP() << "shared CMU plate data absent at " << kPlates << " (set WTIM_REQUIRE_SHARED_DATA=1 to fail)";
  }
  const PlateTable table = read_plate_csv(kPlates);
  ASSERT_TRUE(table.rejected.empty());
  std::optional<PlateTrialSpread> spread[2];
  const char* names[2] = {"large", "small"};
  for (int i = 0; i < 2; ++i) {
    const std::vector<PlateReading> rs = box(table.rows, names[i]);
    ASSERT_EQ(rs.size(), 360u) << names[i];
    const PlateSinkageFit pooled = fit_plate_sinkage(rs);
    std::string why;
    spread[i] = plate_trial_spread(rs, &why);
    ASSERT_TRUE(spread[i]) << names[i] << ": " << why;
    EXPECT_EQ(spread[i]->combinations, 27) << names[i];
    EXPECT_EQ(spread[i]->failed, 0) << names[i];
    EXPECT_GT(spread[i]->k_c_std, *pooled.k_c.std) << names[i];
    EXPECT_GT(spread[i]->k_phi_std, *pooled.k_phi.std) << names[i];
    EXPECT_GT(spread[i]->n_std, *pooled.n.std) << names[i];
    std::printf("%s box: k_c %.3g +- %.2g (within %.2g), k_phi %.4g +- %.2g (within %.2g), n %.3f +- %.3f (within %.3f)\n",
                names[i], *pooled.k_c.value, spread[i]->k_c_std, *pooled.k_c.std, *pooled.k_phi.value,
                spread[i]->k_phi_std, *pooled.k_phi.std, *pooled.n.value, spread[i]->n_std, *pooled.n.std);
  }
  // The same sand in two boxes: within two of their combined between-trial sigmas.
  constexpr double kSigmas = 2.0;
  const auto agree = [&](double a, double sa, double b, double sb) { return std::abs(a - b) <= kSigmas * std::hypot(sa, sb); };
  EXPECT_TRUE(agree(spread[0]->k_phi_mean, spread[0]->k_phi_std, spread[1]->k_phi_mean, spread[1]->k_phi_std));
  EXPECT_TRUE(agree(spread[0]->n_mean, spread[0]->n_std, spread[1]->n_mean, spread[1]->n_std));
  EXPECT_TRUE(agree(spread[0]->k_c_mean, spread[0]->k_c_std, spread[1]->k_c_mean, spread[1]->k_c_std));
}

}  // namespace
}  // namespace wtim::lab
