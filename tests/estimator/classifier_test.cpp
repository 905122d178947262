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

TEST(Classifier, ChiSquareSurvivalMatchesClosedForms) {
  EXPECT_NEAR(chi2_survival(2.0, 2), std::exp(-1.0), 1e-12);  // dof 2: exp(-x/2)
  EXPECT_NEAR(chi2_survival(11.345, 3), 0.01, 1e-4);          // 99 % quantile, dof 3
  EXPECT_NEAR(chi2_survival(3.841, 1), 0.05, 1e-4);
  EXPECT_DOUBLE_EQ(chi2_survival(0.0, 3), 1.0);
}

}  // namespace
}  // namespace wtim::estimator
