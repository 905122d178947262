// The [plant] table: the examples load, and every bad value is an error that
// names its key.
#include <gtest/gtest.h>

#include <string>

#include "plant_fixture.h"
#include "wtim/config/model_config.h"

namespace wtim::plant {
namespace {

const std::string kBase = R"(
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

const std::string kWheel = R"(
[plant.wheels.w0]
node_id = 1
index = 0
load_N = 64.68
torque_constant_Nm_per_A = 0.03
gear_ratio = 20.0
efficiency = 0.9
)";

PlantConfig read(const std::string& plant_tables) {
  const ConfigReader r = ConfigReader::from_string(kBase + plant_tables, "test.toml");
  PlantConfig c = read_plant_config(r, std::string(WTIM_SOURCE_DIR) + "/data/plant");
  r.reject_unknown();
  return c;
}

/// The message of the ConfigError `plant_tables` raises, or "" if none.
std::string error_of(const std::string& plant_tables) {
  try {
    read(plant_tables);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantConfig, ExamplesLoadAndInit) {
  for (const char* file : {"sim_fjs1.toml", "sim_fjs1_4wd.toml", "transition.toml"}) {
    SCOPED_TRACE(file);
    const PlantConfig c = load_plant_config(test::plant_data(file));
    WheelPlant plant;
    std::string error;
    EXPECT_TRUE(plant.init(c, &error)) << error;
  }
}

TEST(PlantConfig, SimBaseIsThePapersTableFourWheelA) {
  const ModelConfig paper = load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml");
  for (const char* file : {"sim_fjs1.toml", "sim_fjs1_4wd.toml", "transition.toml"}) {
    const PlantConfig c = load_plant_config(test::plant_data(file));
    for (int i = 0; i < kNumCoreParams; ++i) EXPECT_EQ(c.truth.params.values[i], paper.params.values[i]) << file << i;
  }
}

TEST(PlantConfig, TruthEffectsComeOnTopOfTheBase) {
  const PlantConfig c = load_plant_config(test::plant_data("sim_fjs1.toml"));
  EXPECT_TRUE(c.truth.options.enabled<SlipSinkage>());
  EXPECT_TRUE(c.truth.options.enabled<DrivetrainFriction>());
  EXPECT_DOUBLE_EQ(c.truth.params.values[kNumCoreParams], 0.1);  // slip_sinkage.n1, the first effect parameter
}

TEST(PlantConfig, TransitionPhasesAreInTimeOrderWithTheirSoils) {
  const PlantConfig c = load_plant_config(test::plant_data("transition.toml"));
  const ModelConfig clay = load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/table6_ugv_clay.toml");
  ASSERT_EQ(c.schedule.size(), 3u);
  EXPECT_EQ(c.schedule[0].start_s, 0.0);
  EXPECT_EQ(c.schedule[1].start_s, 40.0);
  EXPECT_EQ(c.schedule[2].start_s, 80.0);
  EXPECT_EQ(c.schedule[1].model.params.cohesion_Pa(), clay.params.cohesion_Pa());
  EXPECT_EQ(c.schedule[1].model.params[Param::kSinkageExponent], clay.params[Param::kSinkageExponent]);
  // Only the soil changes: the wheel is still the base's.
  EXPECT_EQ(c.schedule[1].model.params.radius_m(), c.truth.params.radius_m());
  EXPECT_DOUBLE_EQ(c.schedule[2].model.params.friction_angle_rad(), 28.0 * kDegToRad);
}

TEST(PlantConfig, ABaseBeforeTheFirstPhase) {
  const PlantConfig c =
      read(kWheel + "[plant.schedule.late]\nstart_s = 5\nsoil_file = \"../paper/table6_ugv_clay.toml\"\n");
  ASSERT_EQ(c.schedule.size(), 2u);
  EXPECT_EQ(c.schedule[0].name, "base");
  EXPECT_EQ(c.schedule[1].start_s, 5.0);
}

TEST(PlantConfig, ErrorsNameTheKeyAndValue) {
  struct Case {
    std::string tables, key, value;
  };
  const std::string w = "[plant.wheels.w0]\nnode_id = 1\nindex = 0\nload_N = 60\ntorque_constant_Nm_per_A = 0.03\n";
  const Case cases[] = {
      {"[plant]\nseed = 1\n", "'plant.wheels", "0"},
      {"[plant.wheels.w0]\nnode_id = 64\nindex = 0\nload_N = 60\ntorque_constant_Nm_per_A = 0.03\n",
       "'plant.wheels.w0.node_id", "64"},
      {"[plant.wheels.w0]\nnode_id = 1\nindex = 0\nload_N = -2\ntorque_constant_Nm_per_A = 0.03\n",
       "'plant.wheels.w0.load_N", "-2"},
      {w + "gear_ratio = 0\n", "'plant.wheels.w0.gear_ratio", "0"},
      {w + "efficiency = 1.5\n", "'plant.wheels.w0.efficiency", "1.5"},
      {w + "sweep_phase = 1.5\n", "'plant.wheels.w0.sweep_phase", "1.5"},
      {w + "[plant.wheels.w1]\nnode_id = 1\nindex = 1\nload_N = 60\ntorque_constant_Nm_per_A = 0.03\n",
       "'plant.wheels.w1.node_id", "1"},
      {w + "[plant.sweep]\nslip_max = 1.0\n", "'plant.sweep.slip_max", "1"},
      {w + "[plant.sweep]\nperiod_s = 0\n", "'plant.sweep.period_s", "0"},
      {w + "[plant.sweep]\nslip_angle_deg = 95\n", "'plant.sweep.slip_angle_deg", "95"},
      {w + "[plant.rates]\nencoder_hz = -1\n", "'plant.rates.encoder_hz", "-1"},
      {w + "[plant.rates]\niq_hz = 5000\n", "'plant.rates.iq_hz", "5000"},
      {w + "[plant.noise]\ncurrent_A = -0.1\n", "'plant.noise.current_A", "-0.1"},
      {w + "[plant]\nseed = 1.5\n", "'plant.seed", "1.5"},
      {w + "[plant]\nlifted_time_constant_s = 0\n", "'plant.lifted_time_constant_s", "0"},
      {w + "[plant.effects.slip_sinkage]\nn1 = 5\n", "'plant.effects.slip_sinkage.n1", "5"},
      {w + "[plant.effects.no_such_effect]\nx = 1\n", "'plant.effects.no_such_effect", ""},
      {w + "[plant.sweep]\nslipmax = 0.5\n", "'plant.sweep.slipmax", ""},
      {w + "[plant.schedule.x]\nstart_s = 0\n", "'plant.schedule.x", ""},
      {w + "[plant.schedule.x]\nstart_s = 0\nsoil_file = \"nope.toml\"\n[plant.schedule.x.soil]\ncohesion = 1\n",
       "'plant.schedule.x", ""},
      {w + "[plant.schedule.x]\nstart_s = 0\n[plant.schedule.x.soil]\ncohesin = 1\n", "'plant.schedule.x.soil.cohesin",
       ""},
      {w + "[plant.schedule.x]\nstart_s = 0\n[plant.schedule.x.soil]\ncohesion = 1\nfriction_angle_deg = 30\n"
           "sinkage_exponent = 1\nk_c = 1000\nk_phi = 800000\nunit_weight = 15000\n",
       "'plant.schedule.x.soil.shear_modulus", "0"},
      {w + "[plant.schedule.x]\nstart_s = 0\nsoil_file = \"no_such_file.toml\"\n", "no_such_file.toml'", ""},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.tables);
    SCOPED_TRACE(c.tables);
    EXPECT_NE(message.find(c.key), std::string::npos) << message;
    if (!c.value.empty()) {
      EXPECT_NE(message.find("= " + c.value), std::string::npos) << message;
    }
  }
}

TEST(PlantConfig, MissingPlantTableIsNamed) { EXPECT_NE(error_of("").find("'plant'"), std::string::npos); }

TEST(PlantConfig, ValidateNamesTheWheelOfACodeBuiltConfig) {
  PlantConfig c = load_plant_config(test::plant_data("sim_fjs1_4wd.toml"));
  c.wheels[2].node_id = c.wheels[0].node_id;
  PlantError e;
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "plant.wheels[2].node_id");
  c = load_plant_config(test::plant_data("sim_fjs1_4wd.toml"));
  c.wheels.push_back(c.wheels[0]);
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "plant.wheels");
  EXPECT_EQ(e.value, 5.0);
}

TEST(PlantConfig, InitRefusesALoadThePhaseCannotCarry) {
  PlantConfig c = load_plant_config(test::plant_data("transition.toml"));
  c.wheels[0].load_N = 1e6;
  WheelPlant plant;
  std::string error;
  ASSERT_FALSE(plant.init(c, &error));
  EXPECT_NE(error.find("load_N"), std::string::npos) << error;
  EXPECT_NE(error.find("cannot_carry_load"), std::string::npos) << error;
  EXPECT_NE(error.find("phase 'a_fjs1'"), std::string::npos) << error;
}

TEST(PlantConfig, WheelConfigMapsNodesToWheels) {
  const PlantConfig c = load_plant_config(test::plant_data("sim_fjs1_4wd.toml"));
  const drivers::WheelConfig w = wheel_config(c);
  ASSERT_EQ(w.num_wheels, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(w.wheels[i].node_id, c.wheels[i].node_id);
    EXPECT_EQ(w.wheels[i].wheel_index, i);
  }
  drivers::WheelConfigError e;
  EXPECT_TRUE(drivers::validate(w, e));
}

}  // namespace
}  // namespace wtim::plant
