#include "wtim/vehicle/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "wtim/config/model_config.h"

namespace wtim::vehicle {

namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

int id_of(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("MuJoCo model has no object '" + name + "'");
  return id;
}

/// The soil class table: class 0 from spec.soil_file, class k from patch k-1.
std::vector<ModelConfig> load_soils(const VehicleSpec& spec) {
  std::vector<ModelConfig> out;
  out.push_back(load_model_config(spec.soil_file));
  for (const SoilPatch& p : spec.soil_patches) out.push_back(load_model_config(p.soil_file));
  for (const ModelConfig& c : out) {
    if (c.params.radius_m() != out[0].params.radius_m() || c.params.width_m() != out[0].params.width_m()) {
      throw std::runtime_error("all soils of a vehicle must share the wheel (radius and width)");
    }
  }
  if (out.size() > 255) throw std::runtime_error("at most 255 soil patches");
  return out;
}

SoilMap make_soil_map(const VehicleSpec& spec) {
  if (spec.soil_patches.empty()) return SoilMap(0);
  const TerrainProfile& t = spec.terrain;
  const int nx = static_cast<int>(std::ceil((t.x_max_m - t.x_min_m) / t.spacing_m)) + 1;
  const int ny = static_cast<int>(std::ceil((t.y_max_m - t.y_min_m) / t.spacing_m)) + 1;
  return SoilMap(t.x_min_m, t.y_min_m, t.spacing_m, nx, ny, [&spec](double x, double y) {
    std::uint8_t cls = 0;
    for (std::size_t k = 0; k < spec.soil_patches.size(); ++k) {  // later patches win
      const SoilPatch& p = spec.soil_patches[k];
      if (x >= p.x_min_m && x <= p.x_max_m && y >= p.y_min_m && y <= p.y_max_m) cls = static_cast<std::uint8_t>(k + 1);
    }
    return cls;
  });
}
}  // namespace

Heightfield make_terrain(const TerrainProfile& t) {
  const int nx = static_cast<int>(std::ceil((t.x_max_m - t.x_min_m) / t.spacing_m)) + 1;
  const int ny = static_cast<int>(std::ceil((t.y_max_m - t.y_min_m) / t.spacing_m)) + 1;
  // z(x) = integral of tan(slope) from x = 0, by the trapezoid rule on a fine
  // grid (the slope is piecewise linear in x, so the error is O(h^2)).
  std::vector<double> z(static_cast<std::size_t>(nx));
  const int sub = 16;
  for (int ix = 0; ix < nx; ++ix) {
    const double x = t.x_min_m + ix * t.spacing_m;
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(x) * sub / t.spacing_m)));
    const double h = x / steps;
    double acc = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double a = k * h, b = (k + 1) * h;
      acc += 0.5 * h * (std::tan(t.slope_deg_at(a) * kPi / 180) + std::tan(t.slope_deg_at(b) * kPi / 180));
    }
    z[static_cast<std::size_t>(ix)] = acc;
  }
  return Heightfield(t.x_min_m, t.y_min_m, t.spacing_m, nx, ny, [&](double x, double) {
    const long ix = std::clamp(std::lround((x - t.x_min_m) / t.spacing_m), 0L, static_cast<long>(nx - 1));
    return z[static_cast<std::size_t>(ix)];
  });
}

std::string build_mjcf(const VehicleSpec& spec, const Heightfield& terrain, double r, double b) {
  std::ostringstream x;
  x << std::setprecision(10);
  const double sx = 0.5 * (terrain.nx() - 1) * terrain.spacing_m();
  const double sy = 0.5 * (terrain.ny() - 1) * terrain.spacing_m();
  const double zmin = terrain.min_height_m();
  const double elevation = std::max(terrain.max_height_m() - zmin, 1e-3);
  const Eigen::Vector3d& L = spec.chassis_size_m;
  const double mc = spec.chassis_mass_kg, mw = spec.wheel_mass_kg;
  x << "<mujoco model=\"" << spec.name << "\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << spec.timestep_s << "\" integrator=\"implicit\" gravity=\"0 0 "
    << -spec.gravity_m_s2 << "\"/>\n"
    << "  <asset>\n    <hfield name=\"terrain\" nrow=\"" << terrain.ny() << "\" ncol=\"" << terrain.nx()
    << "\" size=\"" << sx << ' ' << sy << ' ' << elevation << " 1\"/>\n  </asset>\n"
    << "  <worldbody>\n"
    << "    <light directional=\"true\" pos=\"0 0 10\" dir=\"0 0 -1\"/>\n"
    << "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain\" pos=\"" << terrain.x0_m() + sx << ' '
    << terrain.y0_m() + sy << ' ' << zmin << "\" contype=\"1\" conaffinity=\"1\"/>\n"
    << "    <body name=\"chassis\">\n      <freejoint name=\"chassis\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << mc << "\" diaginertia=\""
    << mc / 12 * (L.y() * L.y() + L.z() * L.z()) << ' ' << mc / 12 * (L.x() * L.x() + L.z() * L.z()) << ' '
    << mc / 12 * (L.x() * L.x() + L.y() * L.y()) << "\"/>\n"
    << "      <geom name=\"chassis\" type=\"box\" size=\"" << L.x() / 2 << ' ' << L.y() / 2 << ' ' << L.z() / 2
    << "\" contype=\"1\" conaffinity=\"1\" rgba=\"0.4 0.5 0.3 1\"/>\n";
  const double i_axle = 0.5 * mw * r * r, i_diam = mw * (3 * r * r + b * b) / 12;
  for (const WheelMount& w : spec.wheels) {
    x << "      <body name=\"wheel_" << w.name << "\" pos=\"" << w.position_m.x() << ' ' << w.position_m.y() << ' '
      << w.position_m.z() << "\">\n"
      << "        <joint name=\"spin_" << w.name << "\" type=\"hinge\" axis=\"0 1 0\" armature=\""
      << spec.wheel_armature_kg_m2 << "\"/>\n"
      << "        <inertial pos=\"0 0 0\" mass=\"" << mw << "\" diaginertia=\"" << i_diam << ' ' << i_axle << ' '
      << i_diam << "\"/>\n"
      << "        <geom name=\"wheel_" << w.name << "\" type=\"cylinder\" size=\"" << r << ' ' << b / 2
      << "\" zaxis=\"0 1 0\" contype=\"0\" conaffinity=\"0\" rgba=\"0.1 0.1 0.1 1\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n  </worldbody>\n  <actuator>\n";
  for (const WheelMount& w : spec.wheels) {
    x << "    <velocity name=\"motor_" << w.name << "\" joint=\"spin_" << w.name << "\" kv=\""
      << spec.motor_gain_N_m_s << "\" forcelimited=\"true\" forcerange=\"" << -spec.motor_torque_limit_Nm << ' '
      << spec.motor_torque_limit_Nm << "\"/>\n";
  }
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

Simulation::Simulation(const VehicleSpec& spec)
    : spec_(spec), terrain_(make_terrain(spec.terrain)), soil_map_(make_soil_map(spec)) {
  if (spec.wheels.empty()) throw std::runtime_error("a vehicle needs wheels");
  const std::vector<ModelConfig> configs = load_soils(spec);
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const std::string name = k == 0 ? spec.soil_file : spec.soil_patches[k - 1].soil_file;
    soils_.push_back(make_soil_class(name, configs[k].params, configs[k].options, spec.static_wheel_load_N(),
                                     spec.damping_ratio, spec.gravity_m_s2));
  }
  settings_.standstill_speed_m_s = spec.standstill_speed_m_s;
  const double r = soils_[0].params.radius_m(), b = soils_[0].params.width_m();
  mjcf_ = build_mjcf(spec, terrain_, r, b);

  // Load from memory through MuJoCo's virtual file system.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "vehicle.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(mjcf_.size())) != 0) {
    throw std::runtime_error("MuJoCo VFS: cannot make the model file");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], mjcf_.data(), mjcf_.size());
  char error[1000] = "";
  m_ = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m_ == nullptr) throw std::runtime_error(std::string("MuJoCo cannot load the vehicle: ") + error);
  d_ = mj_makeData(m_);
  if (d_ == nullptr) {
    mj_deleteModel(m_);
    throw std::runtime_error("MuJoCo: mj_makeData failed");
  }

  // Heights into the hfield, normalised to [0, 1] of its elevation range.
  const double zmin = terrain_.min_height_m();
  const double range = m_->hfield_size[2];
  for (int iy = 0; iy < terrain_.ny(); ++iy) {
    for (int ix = 0; ix < terrain_.nx(); ++ix) {
      m_->hfield_data[m_->hfield_adr[0] + iy * terrain_.nx() + ix] =
          static_cast<float>((terrain_.node_height_m(ix, iy) - zmin) / range);
    }
  }

  chassis_body_ = id_of(m_, mjOBJ_BODY, "chassis");
  for (const WheelMount& w : spec.wheels) {
    wheel_body_.push_back(id_of(m_, mjOBJ_BODY, "wheel_" + w.name));
    wheel_dof_.push_back(m_->jnt_dofadr[id_of(m_, mjOBJ_JOINT, "spin_" + w.name)]);
    wheel_qpos_.push_back(m_->jnt_qposadr[id_of(m_, mjOBJ_JOINT, "spin_" + w.name)]);
    wheel_actuator_.push_back(id_of(m_, mjOBJ_ACTUATOR, "motor_" + w.name));
  }
  results_.resize(spec.wheels.size());
  spin_before_rad_s_.assign(spec.wheels.size(), 0.0);
  applied_torque_Nm_.assign(spec.wheels.size(), 0.0);
  event_counts_.assign(spec.wheels.size(), {});

  // Start pose: wheel centres at the static sinkage over the start point,
  // pitched with the ground along x (terrain is uniform in y).
  const double slope = spec.terrain.slope_deg_at(spec.start_x_m) * kPi / 180;
  const double yaw = spec.start_yaw_deg * kPi / 180;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-slope, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d q0(spec.start_x_m, spec.start_y_m, terrain_.height_m(spec.start_x_m, spec.start_y_m));
  const Eigen::Vector3d N = terrain_.normal(spec.start_x_m, spec.start_y_m);
  const double wheel_z = spec.wheels[0].position_m.z();
  const Eigen::Vector3d c = q0 + N * (r - soils_[0].static_sinkage_m - wheel_z);
  const int qadr = m_->jnt_qposadr[id_of(m_, mjOBJ_JOINT, "chassis")];
  for (int i = 0; i < 3; ++i) d_->qpos[qadr + i] = c[i];
  d_->qpos[qadr + 3] = q.w();
  d_->qpos[qadr + 4] = q.x();
  d_->qpos[qadr + 5] = q.y();
  d_->qpos[qadr + 6] = q.z();
  mj_forward(m_, d_);
}

Simulation::~Simulation() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

double Simulation::time_s() const { return d_->time; }
double Simulation::wheel_speed_rad_s(int i) const { return d_->qvel[wheel_dof_[static_cast<std::size_t>(i)]]; }
double Simulation::wheel_angle_rad(int i) const { return d_->qpos[wheel_qpos_[static_cast<std::size_t>(i)]]; }
Eigen::Vector3d Simulation::wheel_centre_velocity_m_s(int i) const {
  mjtNum vel[6];
  mj_objectVelocity(m_, d_, mjOBJ_XBODY, wheel_body_[static_cast<std::size_t>(i)], vel, 0);
  return Eigen::Vector3d(vel[3], vel[4], vel[5]);
}
double Simulation::wheel_command_rad_s(int i) const { return d_->ctrl[wheel_actuator_[static_cast<std::size_t>(i)]]; }
double Simulation::motor_torque_Nm(int i) const {
  return d_->actuator_force[wheel_actuator_[static_cast<std::size_t>(i)]];
}
int Simulation::engine_contacts() const { return d_->ncon; }

void Simulation::step() {
  step(spec_.drive.left_at(d_->time), spec_.drive.right_at(d_->time), spec_.drive.split_at(d_->time));
}

void Simulation::step(double left_rad_s, double right_rad_s, double split_rad_s) {
  for (std::size_t i = 0; i < wheel_actuator_.size(); ++i) {
    const WheelMount& w = spec_.wheels[i];
    d_->ctrl[wheel_actuator_[i]] = (w.side > 0 ? left_rad_s : right_rad_s) + w.split_share * split_rad_s;
    spin_before_rad_s_[i] = d_->qvel[wheel_dof_[i]];
  }
  mj_step1(m_, d_);  // positions, velocities: xpos, xmat, cvel of this step
  apply_wheel_wrenches();
  mj_step2(m_, d_);  // actuation, acceleration (uses xfrc_applied), integration
  for (std::size_t i = 0; i < wheel_actuator_.size(); ++i) {
    const double force = d_->actuator_force[wheel_actuator_[i]];
    // A clamped force has no velocity derivative in the implicit step.
    const bool clamped = std::abs(force) >= spec_.motor_torque_limit_Nm;
    const double change = d_->qvel[wheel_dof_[i]] - spin_before_rad_s_[i];
    applied_torque_Nm_[i] = clamped ? force : force - spec_.motor_gain_N_m_s * change;
  }
}

void Simulation::apply_wheel_wrenches() {
  const auto start = timing_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  const Road road{&terrain_, &soil_map_, soils_.data(), static_cast<int>(soils_.size())};
  WheelKinematics k;
  k.R_01 = Eigen::Map<const RowMat3>(d_->xmat + 9 * chassis_body_);  // carrier = chassis, axle along y
  mjtNum vel[6];
  mj_objectVelocity(m_, d_, mjOBJ_XBODY, chassis_body_, vel, 0);
  k.Omega_carrier_0_rad_s = Eigen::Vector3d(vel[0], vel[1], vel[2]);
  for (std::size_t i = 0; i < wheel_body_.size(); ++i) {
    const int body = wheel_body_[i];
    mj_objectVelocity(m_, d_, mjOBJ_XBODY, body, vel, 0);  // at the wheel centre (body origin)
    k.p_centre_0_m = Eigen::Map<const Eigen::Vector3d>(d_->xpos + 3 * body);
    k.v_centre_0_m_s = Eigen::Vector3d(vel[3], vel[4], vel[5]);
    k.spin_rad_s = d_->qvel[wheel_dof_[i]];
    WheelResult& res = results_[i];
    wheel_wrench(road, settings_, k, &res);
    // xfrc_applied acts at the body COM: move the moment from the centre.
    const Eigen::Vector3d com = Eigen::Map<const Eigen::Vector3d>(d_->xipos + 3 * body);
    const Eigen::Vector3d moment_com = res.moment_0_Nm + (k.p_centre_0_m - com).cross(res.force_0_N);
    mjtNum* f = d_->xfrc_applied + 6 * body;
    for (int j = 0; j < 3; ++j) {
      f[j] = res.force_0_N[j];
      f[3 + j] = moment_com[j];
    }
    for (int e = 0; e < kNumWheelEvents; ++e) {
      if ((res.events >> e) & 1u) ++event_counts_[i][static_cast<std::size_t>(e)];
    }
  }
  if (timing_) wtim_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ChassisState Simulation::chassis() const {
  ChassisState s;
  s.position_m = Eigen::Map<const Eigen::Vector3d>(d_->xipos + 3 * chassis_body_);
  s.R_0c = Eigen::Map<const RowMat3>(d_->ximat + 9 * chassis_body_);
  mjtNum vel[6];
  mj_objectVelocity(m_, d_, mjOBJ_BODY, chassis_body_, vel, 0);
  s.omega_0_rad_s = Eigen::Vector3d(vel[0], vel[1], vel[2]);
  s.v_0_m_s = Eigen::Vector3d(vel[3], vel[4], vel[5]);
  s.yaw_rad = std::atan2(s.R_0c(1, 0), s.R_0c(0, 0));
  s.pitch_rad = std::asin(std::clamp(-s.R_0c(2, 0), -1.0, 1.0));
  s.roll_rad = std::atan2(s.R_0c(2, 1), s.R_0c(2, 2));
  return s;
}

}  // namespace wtim::vehicle
