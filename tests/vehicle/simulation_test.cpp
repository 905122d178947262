// The MuJoCo integration: the model as built, the wrench shift to the COM,
// and the vehicle at rest on its static sinkage.
#include <gtest/gtest.h>

#include <cmath>

#include <mujoco/mujoco.h>

#include "wtim/vehicle/simulation.h"

namespace wtim::vehicle {
namespace {

VehicleSpec ugv8() { return load_vehicle_spec(WTIM_SOURCE_DIR "/data/vehicle/ugv8.toml"); }

TEST(VehicleModel, WheelGeomsTakeNoPartInMujocoContact) {
  Simulation sim(ugv8());
  const mjModel* m = sim.model();
  int wheels = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name != nullptr && std::string(name).rfind("wheel_", 0) == 0) {
      ++wheels;
      EXPECT_EQ(m->geom_contype[g], 0) << name;
      EXPECT_EQ(m->geom_conaffinity[g], 0) << name;
    }
  }
  EXPECT_EQ(wheels, 8);
  EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 1e-3);
  EXPECT_EQ(sim.num_wheels(), 8);
}

TEST(VehicleModel, BadScenarioKeysAreNamed) {
  const std::string path = testing::TempDir() + "/bad_vehicle.toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("[vehicle]\nname = \"x\"\nsoil = \"a.toml\"\nchassis_mas = 1.0\n", f);
    std::fclose(f);
  }
  try {
    load_vehicle_spec(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.chassis_mass"), std::string::npos) << e.what();
  }
}

std::string spec_error_with(const std::string& appended) {
  std::FILE* in = std::fopen(WTIM_SOURCE_DIR "/data/vehicle/rover4-slope.toml", "r");
  std::string text;
  for (int c; (c = std::fgetc(in)) != EOF;) text += static_cast<char>(c);
  std::fclose(in);
  std::FILE* f = std::fopen((testing::TempDir() + "/patch_spec.toml").c_str(), "w");
  std::fputs((text + appended).c_str(), f);
  std::fclose(f);
  try {
    load_vehicle_spec(testing::TempDir() + "/patch_spec.toml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleModel, SoilPatchesAreReadAndTheirBadKeysNamedWithTheirIndex) {
  const std::string patch = "[[terrain.patch]]\nsoil = \"b.toml\"\nx_range = [1.0, 2.0]\ny_range = [-1.0, 1.0]\n";
  EXPECT_EQ(spec_error_with(patch + patch), "");
  EXPECT_NE(spec_error_with(patch + patch + "bogus = 1\n").find("key 'terrain.patch[1].bogus' is not a known setting"),
            std::string::npos);
  EXPECT_NE(spec_error_with(patch + "[[terrain.patch]]\nsoil = \"b.toml\"\n").find("'terrain.patch[1].x_range' is required"),
            std::string::npos);
  EXPECT_NE(spec_error_with("[extra]\nx = 1\n").find("unknown table [extra]"), std::string::npos);
}

TEST(VehicleModel, XfrcShiftEqualsTheWrenchAtTheWheelCentre) {
  // A COM off the wheel centre: the generalised force of (F, M + (p - c) x F)
  // at the COM must equal that of (F, M) at the centre p.
  Simulation sim(ugv8());
  const mjModel* m = sim.model();
  mjData* d = sim.data();
  const int body = mj_name2id(m, mjOBJ_BODY, "wheel_l2");
  mj_forward(m, d);
  const Eigen::Vector3d F(10, -20, 500), M(3, -40, 7);
  const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
  const Eigen::Vector3d c = p + Eigen::Vector3d(0.02, -0.01, 0.03);  // a hypothetical COM
  const Eigen::Vector3d Mc = M + (p - c).cross(F);
  std::vector<mjtNum> at_centre(static_cast<std::size_t>(m->nv), 0.0), at_com(static_cast<std::size_t>(m->nv), 0.0);
  mj_applyFT(m, d, F.data(), M.data(), p.data(), body, at_centre.data());
  mj_applyFT(m, d, F.data(), Mc.data(), c.data(), body, at_com.data());
  for (int i = 0; i < m->nv; ++i) EXPECT_NEAR(at_com[static_cast<std::size_t>(i)], at_centre[static_cast<std::size_t>(i)], 1e-9);
}

TEST(VehicleModel, RestsOnItsStaticSinkageCarryingItsWeight) {
  Simulation sim(ugv8());
  const double weight = sim.spec().total_mass_kg() * sim.spec().gravity_m_s2;
  for (int k = 0; k < 1000; ++k) sim.step(0.0, 0.0);
  double fz = 0, sinkage = 0;
  for (int i = 0; i < sim.num_wheels(); ++i) {
    fz += sim.wheel(i).force_0_N.z();
    sinkage += sim.wheel(i).model.sinkage_m / sim.num_wheels();
    EXPECT_TRUE(sim.wheel(i).status.ok());
  }
  // At rest the soil (normal stress only) carries the weight; the vertical
  // acceleration has died out (the damper is critical).
  EXPECT_NEAR(fz, weight, 0.01 * weight);
  EXPECT_LT(std::abs(sim.chassis().v_0_m_s.z()), 1e-3);
  EXPECT_GT(sinkage, 0.5 * sim.soils()[0].static_sinkage_m);
  EXPECT_LT(sinkage, 2.0 * sim.soils()[0].static_sinkage_m);
  EXPECT_EQ(sim.engine_contacts(), 0);  // MuJoCo's own contact does not carry the wheels
}

TEST(VehicleModel, WheelsFollowTheirSpeedCommand) {
  Simulation sim(ugv8());
  for (int k = 0; k < 2000; ++k) sim.step(2.0, 1.0);
  for (int i = 0; i < sim.num_wheels(); ++i) {
    const double cmd = sim.spec().wheels[static_cast<std::size_t>(i)].side > 0 ? 2.0 : 1.0;
    EXPECT_NEAR(sim.wheel_speed_rad_s(i), cmd, 0.05 * cmd) << sim.spec().wheels[static_cast<std::size_t>(i)].name;
  }
}

}  // namespace
}  // namespace wtim::vehicle
