// The strict TOML reader: every paper config loads, and every kind of bad
// config is an error that names the key (and the value where there is one).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "wtim/config/model_config.h"

namespace wtim {
namespace {

const std::string kValid = R"(
[soil]
cohesion = 800.0
friction_angle_deg = 37.2
sinkage_exponent = 1.0
k_c = 1370.0
k_phi = 814000.0
shear_modulus = 0.020
unit_weight = 15680.0
[wheel]
radius = 0.092
width = 0.107
[model]
theta_m = [0.25, 0.50]
theta_r = [-0.15, 0.0]
)";

ModelConfig parse(const std::string& text) {
  const ConfigReader r = ConfigReader::from_string(text, "test.toml");
  ModelConfig c = read_model_config(r);
  r.reject_unknown();
  return c;
}

/// The ConfigError message of parsing `text`, or "" if it parsed.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ModelConfig, EveryPaperConfigLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(WTIM_SOURCE_DIR) + "/data/paper")) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_model_config(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_EQ(n, 6);
}

TEST(ModelConfig, ValuesArriveInSiUnits) {
  const ModelConfig c = parse(kValid);
  EXPECT_DOUBLE_EQ(c.params.friction_angle_rad(), 37.2 * kDegToRad);
  EXPECT_DOUBLE_EQ(config_value(c.params, Param::kFrictionAngle), 37.2);
  EXPECT_EQ(c.params.radius_m(), 0.092);
  EXPECT_EQ(c.options.grid.theta_nodes, kDefaultGrid.theta_nodes);
  EXPECT_EQ(c.options.exit_angle, ExitAngleLaw::kLinearInSlip);
}

// Issue 14, item 10: --config /dev/zero read until memory ran out.
TEST(ModelConfig, AFileLargerThanAnyConfigIsRefusedUnread) {
  try {
    (void)ConfigReader::from_file("/dev/zero");
    FAIL() << "/dev/zero was read as a config";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than 1024 KiB"), std::string::npos) << e.what();
  }
}

TEST(ModelConfig, UnknownKeyIsNamed) {
  const std::string e = error_of(kValid + "[effects]\nfoo = 1\n");
  EXPECT_NE(e.find("'effects.foo'"), std::string::npos) << e;
  const std::string typo = error_of(replaced(kValid, "width = 0.107", "widht = 0.107"));
  EXPECT_NE(typo.find("'wheel.widht'"), std::string::npos) << typo;
}

TEST(ModelConfig, MissingRequiredKeyIsNamed) {
  const std::string e = error_of(replaced(kValid, "cohesion = 800.0", ""));
  EXPECT_NE(e.find("'soil.cohesion'"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  const std::string wong = error_of(replaced(kValid, "theta_m", "shear = \"wong\"\ntheta_m"));
  EXPECT_NE(wong.find("'soil.residual_shear_ratio'"), std::string::npos) << wong;
}

TEST(ModelConfig, WrongTypeNamesKeyAndValue) {
  const std::string e = error_of(replaced(kValid, "friction_angle_deg = 37.2", "friction_angle_deg = \"steep\""));
  EXPECT_NE(e.find("'soil.friction_angle_deg'"), std::string::npos) << e;
  EXPECT_NE(e.find("steep"), std::string::npos) << e;
  const std::string arr = error_of(replaced(kValid, "theta_m = [0.25, 0.50]", "theta_m = [0.25]"));
  EXPECT_NE(arr.find("'model.theta_m'"), std::string::npos) << arr;
  const std::string b = error_of(replaced(kValid, "width = 0.107", "width = 0.107\nsidewalls = 1"));
  EXPECT_NE(b.find("'wheel.sidewalls'"), std::string::npos) << b;
}

TEST(ModelConfig, UnknownChoiceListsTheAllowedOnes) {
  const std::string e = error_of(replaced(kValid, "theta_m", "pressure = \"bekkar\"\ntheta_m"));
  EXPECT_NE(e.find("'model.pressure'"), std::string::npos) << e;
  EXPECT_NE(e.find("\"reece\""), std::string::npos) << e;
  EXPECT_NE(e.find("bekkar"), std::string::npos) << e;
}

TEST(ModelConfig, OutOfDomainValueIsNamedInConfigUnits) {
  const std::string e = error_of(replaced(kValid, "friction_angle_deg = 37.2", "friction_angle_deg = 95"));
  EXPECT_NE(e.find("'soil.friction_angle_deg' = 95"), std::string::npos) << e;
  const std::string mu = error_of(replaced(kValid, "width = 0.107", "width = 0.107\ngrouser_area_ratio = 1.5"));
  EXPECT_NE(mu.find("'wheel.grouser_area_ratio' = 1.5"), std::string::npos) << mu;
}

TEST(ModelConfig, GridMustBeACompiledSize) {
  const std::string e = error_of(replaced(kValid, "theta_m", "grid = [5, 3]\ntheta_m"));
  EXPECT_NE(e.find("'model.grid'"), std::string::npos) << e;
  EXPECT_NE(e.find("[8, 4]"), std::string::npos) << e;
  EXPECT_NO_THROW(parse(replaced(kValid, "theta_m", "grid = [16, 8]\ntheta_m")));
}

TEST(ModelConfig, ExactlyOneExitAngleLaw) {
  EXPECT_NE(error_of(replaced(kValid, "theta_r = [-0.15, 0.0]", "")).find("exactly one"), std::string::npos);
  EXPECT_NE(error_of(replaced(kValid, "theta_r = [-0.15, 0.0]", "theta_r = [-0.15, 0.0]\nrut_ratio = [0.3, 0.0]"))
                .find("exactly one"),
            std::string::npos);
  const ModelConfig rut = parse(replaced(kValid, "theta_r = [-0.15, 0.0]", "rut_ratio = [0.3, 0.1]"));
  EXPECT_EQ(rut.options.exit_angle, ExitAngleLaw::kRutRatio);
}

TEST(ModelConfig, SyntaxErrorGivesTheLine) {
  const std::string e = error_of("[soil]\ncohesion = = 3\n");
  EXPECT_NE(e.find("test.toml:2"), std::string::npos) << e;
}

TEST(ModelConfig, MissingFileIsNamed) {
  try {
    load_model_config("/nonexistent/wtim.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/wtim.toml"), std::string::npos);
  }
}

}  // namespace
}  // namespace wtim

namespace wtim {
namespace {

TEST(ConfigReaderList, ReadsAnyLengthAndNamesABadEntry) {
  const ConfigReader r = ConfigReader::from_string("[w]\nloads = [1, 2.5, 3]\nbad = [1, \"x\"]\nnot = 4\n", "l.toml");
  const auto loads = r.optional_number_list("w.loads");
  ASSERT_TRUE(loads.has_value());
  EXPECT_EQ(*loads, (std::vector<double>{1.0, 2.5, 3.0}));
  EXPECT_FALSE(r.optional_number_list("w.absent").has_value());
  try {
    (void)r.optional_number_list("w.bad");
    ADD_FAILURE() << "a string in a number list must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("w.bad"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)r.optional_number_list("w.not"), ConfigError);
}

}  // namespace
}  // namespace wtim
