// Eq 1-7: from the wheel carrier's state in the world frame Sigma_0 to the
// contact frame Sigma_2, and the soil wrench back to Sigma_1 and Sigma_0.
//
// Notation (Drake's monogram style): R_AB rotates coordinates in frame B into
// frame A, so R_01 is the paper's R_1^0.
#pragma once

#include <cmath>

#include "wtim/contact_state.h"
#include "wtim/scalar_math.h"

namespace wtim {

/// What a multibody solver knows about one wheel (eq 1, 2, 7).
template <typename T>
struct CarrierState {
  Mat3<T> R_01 = Mat3<T>::Identity();       ///< carrier frame Sigma_1 in the world Sigma_0
  Vec3<T> v_0_m_s = Vec3<T>::Zero();        ///< carrier-centre velocity in Sigma_0
  Vec3<T> Omega_0_rad_s = Vec3<T>::Zero();  ///< carrier angular velocity in Sigma_0
  T spin_rad_s = T(0);                      ///< wheel speed relative to the carrier, about y1
  Vec3<T> N_0 = Vec3<T>(T(0), T(0), T(1));  ///< unit ground normal in Sigma_0 (eq 1)
  T centre_distance_m = T(0);               ///< d, from the road module
};

/// The rotations found on the way to Sigma_2, kept to map the wrench back.
template <typename T>
struct FrameChain {
  Mat3<T> R_01 = Mat3<T>::Identity();
  Mat3<T> R_12 = Mat3<T>::Identity();  ///< includes the 180 deg turn of eq 6 when taken
  bool reversed = false;               ///< eq 6 turn taken (v_x < 0)

  Mat3<T> R_02() const { return R_01 * R_12; }
};

/// R_2^1 of eq 4: a rotation about y1 by theta_y.
template <typename T>
Mat3<T> rotation_about_y(const T& theta_y) {
  using std::cos;
  using std::sin;
  const T c = cos(theta_y), s = sin(theta_y);
  Mat3<T> R;
  R << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return R;
}

/// theta_y of eq 3, in the exact form atan2(N^x1, N^z1) (ERRATA eq 3): x2 is
/// then perpendicular to N for any tilt, not only when N^y1 = 0.
template <typename T>
T pitch_to_ground(const Vec3<T>& N_1) {
  using std::atan2;
  return atan2(N_1.x(), N_1.z());
}

/// Eq 6's 180 deg turn about z2: x and y reverse.
template <typename T>
Mat3<T> half_turn_about_z() {
  Mat3<T> turn = Mat3<T>::Identity();
  turn(0, 0) = T(-1);
  turn(1, 1) = T(-1);
  return turn;
}

/// Eq 6's turn applied to a state already in Sigma_2 (and its chain): the
/// velocities along x2 and y2 reverse, and so does the tilt, N^y2 (eq 8).
/// A multibody solver takes it when a wheel's spin, not its travel, sets the
/// direction of motion.
template <typename T>
void turn_contact_frame(ContactState<T>* s, FrameChain<T>* chain) {
  s->velocity_m_s.x() = -s->velocity_m_s.x();
  s->velocity_m_s.y() = -s->velocity_m_s.y();
  s->angular_velocity_rad_s.x() = -s->angular_velocity_rad_s.x();
  s->angular_velocity_rad_s.y() = -s->angular_velocity_rad_s.y();
  s->tilt_rad = -s->tilt_rad;
  chain->R_12 = chain->R_12 * half_turn_about_z<T>();
  chain->reversed = !chain->reversed;
}

/// Eq 3-8: the contact state in Sigma_2.  Fills `chain` for mapping back.
template <typename T>
ContactState<T> to_contact_frame(const CarrierState<T>& in, FrameChain<T>* chain) {
  using std::asin;
  chain->R_01 = in.R_01;
  const Vec3<T> N_1 = in.R_01.transpose() * in.N_0;
  chain->R_12 = rotation_about_y(pitch_to_ground(N_1));
  chain->reversed = false;

  const Vec3<T> v_1 = in.R_01.transpose() * in.v_0_m_s;
  Vec3<T> omega_1 = in.R_01.transpose() * in.Omega_0_rad_s;
  omega_1.y() += in.spin_rad_s;  // eq 7: the spin is about the axle y1 = y2

  if ((chain->R_12.transpose() * v_1).x() < 0.0) {  // eq 6: only forward motion is modelled
    chain->R_12 = chain->R_12 * half_turn_about_z<T>();
    chain->reversed = true;
  }
  const Mat3<T> R_20 = chain->R_02().transpose();
  ContactState<T> out;
  out.velocity_m_s = chain->R_12.transpose() * v_1;
  out.angular_velocity_rad_s = chain->R_12.transpose() * omega_1;
  out.centre_distance_m = in.centre_distance_m;
  const Vec3<T> N_2 = R_20 * in.N_0;
  out.tilt_rad = asin(clamp(N_2.y(), T(-1), T(1)));  // eq 8
  out.gravity_z2 = (R_20 * Vec3<T>(T(0), T(0), T(1))).z();
  return out;
}

/// The Sigma_2 wrench expressed in Sigma_1 (about the same point).
template <typename T>
Wrench<T> wrench_in_carrier_frame(const Wrench<T>& w_2, const FrameChain<T>& chain) {
  return Wrench<T>{chain.R_12 * w_2.force_N, chain.R_12 * w_2.moment_Nm};
}

/// The Sigma_2 wrench expressed in the world frame Sigma_0 (about the same point).
template <typename T>
Wrench<T> wrench_in_world_frame(const Wrench<T>& w_2, const FrameChain<T>& chain) {
  const Mat3<T> R_02 = chain.R_02();
  return Wrench<T>{R_02 * w_2.force_N, R_02 * w_2.moment_Nm};
}

}  // namespace wtim
