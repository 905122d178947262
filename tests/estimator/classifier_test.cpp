// data/soils.toml and the Mahalanobis classifier.
#include <gtest/gtest.h>

#include <set>

#include "wtim/config/config_reader.h"
#include "wtim/estimator/classifier.h"

namespace wtim::estimator {
namespace {

SoilLibrary library() { return SoilLibrary::load(std::string(WTIM_SOURCE_DIR) + "/data/soils.toml"); }

const FreeParameters kCPhiK = FreeParameters::parse("c,phi,K");

/// The class's own values as an estimate of covariance `scale` x its spread.
void class_point(const SoilClass& c, double scale, Eigen::VectorXd* x, Eigen::MatrixXd* cov) {
  *x = Eigen::VectorXd::Zero(3);
  *cov = Eigen::MatrixXd::Zero(3, 3);
  for (int i = 0; i < 3; ++i) {
    const SoilValue* v = c.find(kCPhiK.id(i));
    (*x)[i] = v->value_si;
    (*cov)(i, i) = scale * scale * v->std_si * v->std_si;
  }
}

TEST(SoilLibrary, EveryClassHasAStableIdASourceAndASpread) {
  const SoilLibrary lib = library();
  std::set<std::string> ids;
  for (const SoilClass& c : lib.classes()) {
    EXPECT_TRUE(ids.insert(c.id).second) << c.id;
    EXPECT_FALSE(c.source.empty()) << c.id;
    EXPECT_FALSE(c.spread_source.empty()) << c.id;
    for (const SoilValue& v : c.values) EXPECT_GT(v.std_si, 0.0) << c.id << " " << param_info(v.id).path;
  }
  for (const char* id : {"fjs1", "wtim_table2_sand", "wtim_table6_clay", "wong_dry_sand", "wong_sandy_loam",
                         "wong_heavy_clay", "wong_snow_us", "lunar_soil_lrv", "chrono_lete_sand"}) {
    EXPECT_NE(lib.find(id), nullptr) << id;
  }
  const SoilClass* lete = lib.find("chrono_lete_sand");
  ASSERT_NE(lete, nullptr);
  EXPECT_DOUBLE_EQ(lete->find(Param::kShearModulus)->value_si, 0.012);
  EXPECT_DOUBLE_EQ(lete->find(Param::kSinkageExponent)->value_si, 0.793);
}

TEST(SoilLibrary, RejectsDuplicateIdsMissingSourcesAndUnknownKeys) {
  const std::string entry =
      "[[soil]]\nid = \"a\"\nnumber = 1\nname = \"A\"\nsource = \"s\"\nspread_source = \"cv\"\ncv = 0.3\n"
      "cohesion = 100.0\n";
  EXPECT_NO_THROW(SoilLibrary::parse(entry, "ok.toml"));
  EXPECT_THROW(SoilLibrary::parse(entry + entry, "dup.toml"), ConfigError);
  std::string other_id = entry;
  other_id.replace(other_id.find("\"a\""), 3, "\"b\"");
  EXPECT_THROW(SoilLibrary::parse(entry + other_id, "dup_number.toml"), ConfigError);  // same number
  std::string no_number = entry;
  no_number.erase(no_number.find("number = 1\n"), 11);
  EXPECT_THROW(SoilLibrary::parse(no_number, "no_number.toml"), ConfigError);
  EXPECT_THROW(SoilLibrary::parse("[[soil]]\nid = \"a\"\nname = \"A\"\nspread_source = \"cv\"\ncv = 0.3\n"
                                  "cohesion = 100.0\n",
                                  "nosource.toml"),
               ConfigError);
  EXPECT_THROW(SoilLibrary::parse(entry + "cohesoin = 1.0\n", "typo.toml"), ConfigError);
  EXPECT_THROW(SoilLibrary::parse("[[soil]]\nid = \"a\"\nname = \"A\"\nsource = \"s\"\nspread_source = \"x\"\n"
                                  "cohesion = 100.0\n",
                                  "nospread.toml"),
               ConfigError);
}

std::string parse_error(const std::string& text) {
  try {
    SoilLibrary::parse(text, "lib.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SoilLibrary, ErrorsNameTheClassKeyAndValueLikeEveryConfigError) {
  const std::string a =
      "[[soil]]\nid = \"a\"\nnumber = 1\nname = \"A\"\nsource = \"s\"\nspread_source = \"cv\"\ncv = 0.3\n"
      "cohesion = 100.0\n";
  std::string b = a;
  b.replace(b.find("\"a\""), 3, "\"b\"");
  b.replace(b.find("number = 1"), 10, "number = 2");
  EXPECT_EQ(parse_error(a + b), "");
  EXPECT_EQ(parse_error(a + b + "cohesoin = 1.0\n"),
            "lib.toml: key 'soil[1].cohesoin' is not a soil parameter or a known field");
  EXPECT_EQ(parse_error(a + b + "range.cohesion = [200.0, 300.0]\n"),
            "lib.toml: key 'soil[1].range.cohesion' must contain the value 100.000000");
  EXPECT_EQ(parse_error(a + "[extra]\nx = 1\n"), "lib.toml: key 'extra.x' is not a known setting (misspelt, or in the wrong table?)");
  EXPECT_EQ(parse_error("soil = 3\n"), "lib.toml: key 'soil' must be an array of tables ([[soil]]), got 3");
  EXPECT_EQ(parse_error(a + b.substr(0, b.find("number")) + "number = 1.5\n"),
            "lib.toml: key 'soil[1].number' must be a whole number, got 1.5");
}

TEST(Classifier, EachClassIsRecognisedAtItsOwnValues) {
  const SoilLibrary lib = library();
  for (const SoilClass& c : lib.classes()) {
    if (c.find(Param::kShearModulus) == nullptr) continue;  // Wong-shear class: no Janosi K
    Eigen::VectorXd x;
    Eigen::MatrixXd cov;
    class_point(c, 0.1, &x, &cov);
    const Classification r = classify(lib, kCPhiK, x, cov);
    EXPECT_EQ(r.id, c.id);
    EXPECT_GT(r.confidence, 0.5) << c.id;
  }
}

TEST(Classifier, FarFromEveryClassIsUnknown) {
  const SoilLibrary lib = library();
  Eigen::VectorXd x(3);
  x << 40000.0, 5.0 * kDegToRad, 0.15;  // no such soil in the library
  const Classification r = classify(lib, kCPhiK, x, Eigen::MatrixXd::Identity(3, 3) * 1e-10);
  EXPECT_EQ(r.id, kUnknownSoil);
  EXPECT_EQ(r.confidence, 0.0);
  EXPECT_FALSE(r.ranked.empty());
}

TEST(Classifier, AVagueEstimateIsNotConfident) {
  const SoilLibrary lib = library();
  const SoilClass* c = lib.find("wong_dry_sand");
  Eigen::VectorXd x;
  Eigen::MatrixXd cov;
  class_point(*c, 20.0, &x, &cov);  // sigma 20x the class spread: it could be anything
  EXPECT_LT(classify(lib, kCPhiK, x, cov).confidence, 0.5);
}

/// A weak prior on c, phi and K around `mean` (the parameter table's widths).
Prior weak_prior_at(const Eigen::VectorXd& mean) {
  Params<double> p;
  for (int i = 0; i < 3; ++i) p[kCPhiK.id(i)] = mean[i];
  return weak_prior(kCPhiK, p);
}

constexpr double kDistanceTolerance = 1e-9;  ///< relative, on d^2: the canonical form against the direct one

TEST(Classifier, WithoutAFitPriorTheDistanceIsTheEstimatesMahalanobisDistance) {
  const SoilLibrary lib = library();
  Eigen::VectorXd x(3);
  x << 900.0, 35.0 * kDegToRad, 0.017;
  Eigen::MatrixXd cov(3, 3);  // correlated, as a fit's is
  cov << 150.0 * 150.0, 0.3 * 150.0 * 0.015, -0.2 * 150.0 * 5e-4,  //
      0.3 * 150.0 * 0.015, 0.015 * 0.015, 0.1 * 0.015 * 5e-4,      //
      -0.2 * 150.0 * 5e-4, 0.1 * 0.015 * 5e-4, 5e-4 * 5e-4;
  const Classification r = classify(lib, kCPhiK, x, cov);
  for (const ClassMatch& m : r.ranked) {
    const SoilClass& c = *lib.find(m.id);
    if (m.dims != 3) continue;
    Eigen::VectorXd d(3);
    Eigen::MatrixXd s = cov;
    for (int i = 0; i < 3; ++i) {
      d[i] = x[i] - c.find(kCPhiK.id(i))->value_si;
      s(i, i) += std::pow(c.find(kCPhiK.id(i))->std_si, 2);
    }
    const double direct = d.dot(s.ldlt().solve(d));
    EXPECT_NEAR(m.mahalanobis_sq, direct, kDistanceTolerance * std::max(1.0, direct)) << m.id;
    EXPECT_EQ(m.informed_dims, 3) << m.id;
  }
}

TEST(Classifier, AnEstimateThatIsStillItsPriorIsNotScoredAsAMeasurement) {
  // Heavy clay measured in phi and K only: c stays at the sand start's weak
  // prior (1 kPa +- 2 kPa).  Scored as a measurement, that c rules heavy clay
  // (69 kPa) out; with the prior taken out it is simply unknown.
  const SoilLibrary lib = library();
  const SoilClass& clay = *lib.find("wong_heavy_clay");
  Eigen::VectorXd start(3);
  start << 1000.0, 30.0 * kDegToRad, 0.01;
  const Prior prior = weak_prior_at(start);
  Eigen::VectorXd x(3);
  x << start[0], clay.find(Param::kFrictionAngle)->value_si, clay.find(Param::kShearModulus)->value_si;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(3, 3);
  cov(0, 0) = prior.std_si[0] * prior.std_si[0];  // the prior's, exactly: no data on c
  cov(1, 1) = std::pow(0.5 * kDegToRad, 2);
  cov(2, 2) = std::pow(2e-4, 2);
  EXPECT_NE(classify(lib, kCPhiK, x, cov).id, clay.id);
  const Classification r = classify(lib, kCPhiK, x, cov, &prior);
  EXPECT_EQ(r.id, clay.id);
  EXPECT_EQ(r.ranked.front().informed_dims, 2);
}

TEST(Classifier, NoDataBeyondAClassPriorFavoursNoClass) {
  // Fitted with fjs1 as its prior and no data: the estimate is the prior.
  // Counting the prior as evidence would say fjs1 with confidence; the data
  // say nothing, so every class of the same dims is equally probable.
  const SoilLibrary lib = library();
  const SoilClass& fjs1 = *lib.find("fjs1");
  Eigen::VectorXd x;
  Eigen::MatrixXd cov;
  class_point(fjs1, 1.0, &x, &cov);
  Prior prior;
  for (int i = 0; i < 3; ++i) {
    prior.mean_si[static_cast<std::size_t>(i)] = x[i];
    prior.std_si[static_cast<std::size_t>(i)] = std::sqrt(cov(i, i));
  }
  EXPECT_GT(classify(lib, kCPhiK, x, cov).confidence, 0.5);
  const Classification r = classify(lib, kCPhiK, x, cov, &prior);
  int full = 0;
  for (const ClassMatch& m : r.ranked) full += m.dims == 3 ? 1 : 0;
  ASSERT_GT(full, 1);
  for (const ClassMatch& m : r.ranked) {
    if (m.dims != 3) continue;
    EXPECT_NEAR(m.probability, 1.0 / full, 1e-9) << m.id;
    EXPECT_EQ(m.informed_dims, 0) << m.id;
    EXPECT_DOUBLE_EQ(m.p_value, 1.0) << m.id;
  }
}

TEST(Classifier, ACovarianceThatIsNotPositiveDefiniteIsUnknown) {
  const SoilLibrary lib = library();
  Eigen::VectorXd x;
  Eigen::MatrixXd cov;
  class_point(*lib.find("fjs1"), 0.1, &x, &cov);
  cov(1, 1) = 0.0;
  EXPECT_EQ(classify(lib, kCPhiK, x, cov).id, kUnknownSoil);
  cov(1, 1) = std::nan("");
  EXPECT_EQ(classify(lib, kCPhiK, x, cov).id, kUnknownSoil);
}

TEST(Classifier, ChiSquareSurvivalMatchesClosedForms) {
  EXPECT_NEAR(chi2_survival(2.0, 2), std::exp(-1.0), 1e-12);  // dof 2: exp(-x/2)
  EXPECT_NEAR(chi2_survival(11.345, 3), 0.01, 1e-4);          // 99 % quantile, dof 3
  EXPECT_NEAR(chi2_survival(3.841, 1), 0.05, 1e-4);
  EXPECT_DOUBLE_EQ(chi2_survival(0.0, 3), 1.0);
}

}  // namespace
}  // namespace wtim::estimator
