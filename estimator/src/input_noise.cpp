#include "wtim/estimator/input_noise.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <ceres/jet.h>

#include "wtim/estimator/sample_cost.h"
#include "wtim/evaluator.h"
#include "wtim/kinematics.h"

namespace wtim::estimator {

namespace {
using Jet3 = ceres::Jet<double, 3>;  // d/dh, d/ds, d/dbeta
using Jet2 = ceres::Jet<double, 2>;

constexpr int kDh = 0, kDs = 1, kDbeta = 2;
}  // namespace

bool input_jacobian(const Params<double>& p, const ModelOptions& opt, const FitSample& s, double sinkage_m,
                    InputJacobian* g) {
  const Params<Jet3> pj = p.cast<Jet3>();
  WheelOutput<Jet3> out;
  const Status st =
      evaluate_at_sinkage(pj, opt, Jet3(sinkage_m, kDh), Jet3(s.slip, kDs), Jet3(s.slip_angle_rad, kDbeta), &out);
  if (!st.ok()) return false;
  const Jet3 fz = out.wrench.force_N.z();
  if (!(std::abs(fz.v[kDh]) > 0.0) || !std::isfinite(fz.v[kDh])) return false;
  const double dh_ds = -fz.v[kDs] / fz.v[kDh];
  const double dh_dbeta = -fz.v[kDbeta] / fz.v[kDh];
  const double dh_dw = 1.0 / fz.v[kDh];
  const std::array<Jet3, kNumChannels> y = predicted_channels(pj, opt, out, s);
  for (int c = 0; c < kNumChannels; ++c) {
    const Jet3& yc = y[static_cast<std::size_t>(c)];
    (*g)(c, static_cast<int>(Input::kSlip)) = yc.v[kDs] + yc.v[kDh] * dh_ds;
    (*g)(c, static_cast<int>(Input::kSlipAngle)) = yc.v[kDbeta] + yc.v[kDh] * dh_dbeta;
    (*g)(c, static_cast<int>(Input::kLoad)) = yc.v[kDh] * dh_dw;
  }
  return g->allFinite();
}

bool make_whitening(const FitSample& s, const InputJacobian& g, ResidualWhitening* w) {
  w->active = false;
  if (!s.has_input_noise()) return false;
  using Matrix4 = Eigen::Matrix<double, kNumChannels, kNumChannels>;
  Matrix4 sigma = Matrix4::Identity();  // absent channels: an identity block, their residual is 0
  for (int i = 0; i < kNumChannels; ++i) {
    if (!s.has(i)) continue;
    for (int j = 0; j < kNumChannels; ++j) {
      if (!s.has(j)) continue;
      double v = i == j ? s.sigma[static_cast<std::size_t>(i)] * s.sigma[static_cast<std::size_t>(i)] : 0.0;
      for (int u = 0; u < kNumInputs; ++u) {
        // The load's noise is in the equilibrium residual (sample_cost.h).
        if (u == static_cast<int>(Input::kLoad)) continue;
        const double su = s.input_sigma[static_cast<std::size_t>(u)];
        v += g(i, u) * g(j, u) * su * su;
      }
      sigma(i, j) = v;
    }
  }
  w->sigma = s.sigma;
  const Eigen::LLT<Matrix4> llt(sigma);
  if (llt.info() != Eigen::Success) return false;
  w->chol = llt.matrixL();
  w->inv_chol = llt.matrixL().solve(Matrix4::Identity());
  Eigen::Matrix<double, kNumChannels, 1> response = Eigen::Matrix<double, kNumChannels, 1>::Zero();
  Eigen::Matrix<double, kNumChannels, 1> load = Eigen::Matrix<double, kNumChannels, 1>::Zero();
  const double slip_sigma = s.input_sigma[static_cast<std::size_t>(Input::kSlip)];
  const double load_sigma = s.input_sigma[static_cast<std::size_t>(Input::kLoad)];
  for (int i = 0; i < kNumChannels; ++i) {
    if (!s.has(i)) continue;
    response[i] = g(i, static_cast<int>(Input::kSlip)) * slip_sigma;
    load[i] = g(i, static_cast<int>(Input::kLoad)) * load_sigma;
  }
  w->slip_response = w->inv_chol * response;
  w->load_response = w->inv_chol * load;
  w->active = w->inv_chol.allFinite() && w->slip_response.allFinite() && w->load_response.allFinite();
  return w->active;
}

bool whiten_sample(const Params<double>& p, const ModelOptions& opt, const FitSample& s, double sinkage_m,
                   ResidualWhitening* w) {
  w->active = false;
  if (!s.has_input_noise()) return false;
  InputJacobian g;
  if (!input_jacobian(p, opt, s, sinkage_m, &g)) return false;
  return make_whitening(s, g, w);
}

std::array<double, kNumChannels> profile_load(const ResidualWhitening& w, const std::array<double, kNumChannels>& white) {
  if (!w.active) return white;
  const Eigen::Map<const Eigen::Matrix<double, kNumChannels, 1>> r(white.data());
  const double a = w.load_response.dot(r) / (1.0 + w.load_response.squaredNorm());
  std::array<double, kNumChannels> out{};
  Eigen::Map<Eigen::Matrix<double, kNumChannels, 1>>(out.data()) = r - a * w.load_response;
  return out;
}

double slip_sigma_from_speeds(double omega_rad_s, double ground_speed_m_s, double radius_m, double omega_std_rad_s,
                              double ground_speed_std_m_s) {
  const Jet2 s = slip_from_speeds(Jet2(omega_rad_s, 0), Jet2(ground_speed_m_s, 1), Jet2(radius_m));
  return std::hypot(s.v[0] * omega_std_rad_s, s.v[1] * ground_speed_std_m_s);
}

double slip_angle_sigma_from_velocity(double v_x_m_s, double v_y_m_s, double velocity_std_m_s) {
  if (std::abs(v_x_m_s) + std::abs(v_y_m_s) == 0.0) return 0.0;
  const Jet2 b = slip_angle_from_velocity(Jet2(v_x_m_s, 0), Jet2(v_y_m_s, 1));
  return std::hypot(b.v[0], b.v[1]) * velocity_std_m_s;
}

}  // namespace wtim::estimator
