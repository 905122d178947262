#include "wtim/estimator/feed_forward.h"

#include <cmath>

#include <ceres/jet.h>

#include "wtim/equilibrium.h"
#include "wtim/max_drawbar.h"

namespace wtim::estimator {

namespace {
constexpr int kJetDim = kMaxFreeParams + 1;  // the free parameters, then the sinkage
using Jet = ceres::Jet<double, kJetDim>;
constexpr double kSlipStep = 1e-2;  ///< central differences in slip for the optimum's curvature

struct Sensitivity {
  double drawbar_N = 0.0, torque_Nm = 0.0;
  Eigen::VectorXd d_drawbar, d_torque;  ///< total derivatives wrt theta at F_z = W
};

Status sensitivity(const EstimateView& e, double load_N, double slip, double beta, Sensitivity* out) {
  const FitModel& m = *e.model;
  const int k = m.free.size();
  const Params<double> p = m.with(e.theta_si);
  EquilibriumResult eq;
  Status st = solve_equilibrium(p, m.options, load_N, slip, beta, {}, &eq);
  if (!st.ok()) return st;
  Params<Jet> pj = p.cast<Jet>();
  for (int i = 0; i < k; ++i) pj[m.free.id(i)].v[i] = 1.0;
  const Jet h(eq.output.sinkage_m, kMaxFreeParams);
  WheelOutput<Jet> o;
  st = evaluate_at_sinkage(pj, m.options, h, Jet(slip), Jet(beta), &o);
  if (!st.ok()) return st;
  const Jet& fz = o.wrench.force_N.z();
  const Jet& dp = o.wrench.force_N.x();
  const Jet tq = o.torque_Nm();
  const double dfz_dh = fz.v[kMaxFreeParams];
  if (!(std::abs(dfz_dh) > 0.0)) return make_status(StatusCode::kNumericalFailure, "dFz/dh", 0.0, "is zero");
  out->drawbar_N = dp.a;
  out->torque_Nm = tq.a;
  out->d_drawbar.resize(k);
  out->d_torque.resize(k);
  for (int i = 0; i < k; ++i) {
    const double dh = -fz.v[i] / dfz_dh;  // implicit function theorem on F_z(theta, h) = W
    out->d_drawbar[i] = dp.v[i] + dp.v[kMaxFreeParams] * dh;
    out->d_torque[i] = tq.v[i] + tq.v[kMaxFreeParams] * dh;
  }
  return Status::Ok();
}

double delta_sigma(const Eigen::VectorXd& g, const Eigen::MatrixXd& cov) {
  return std::sqrt(std::max(0.0, g.dot(cov * g)));
}

}  // namespace

Status traction_at(const EstimateView& e, double load_N, double slip, double beta, TractionPoint* out) {
  Sensitivity s;
  const Status st = sensitivity(e, load_N, slip, beta, &s);
  if (!st.ok()) return st;
  const bool outside = !e.range.contains(slip, load_N);
  out->slip = slip;
  out->drawbar_N = {s.drawbar_N, delta_sigma(s.d_drawbar, e.covariance_si), outside};
  out->torque_Nm = {s.torque_Nm, delta_sigma(s.d_torque, e.covariance_si), outside};
  return Status::Ok();
}

Status traction_curve(const EstimateView& e, double load_N, double slip_from, double slip_to, int points, double beta,
                      std::vector<TractionPoint>* out) {
  out->clear();
  for (int i = 0; i < points; ++i) {
    const double s = points == 1 ? slip_from : slip_from + (slip_to - slip_from) * i / (points - 1);
    TractionPoint pt;
    const Status st = traction_at(e, load_N, s, beta, &pt);
    if (!st.ok()) return st;
    out->push_back(pt);
  }
  return Status::Ok();
}

Status torque_for_slip(const EstimateView& e, double load_N, double target_slip, double beta, Uncertain* torque_Nm) {
  TractionPoint pt;
  const Status st = traction_at(e, load_N, target_slip, beta, &pt);
  *torque_Nm = pt.torque_Nm;
  return st;
}

Status max_drawbar(const EstimateView& e, double load_N, double slip_from, double slip_to, double beta,
                   MaxDrawbar* out) {
  // The search is firmware_lib's (the vehicle's slope prediction uses it too);
  // the uncertainty of its result is the estimator's, below.
  DrawbarPeak found;
  const Status searched = find_max_drawbar(e.model->with(e.theta_si), e.model->options, load_N, slip_from, slip_to,
                                           beta, MaxDrawbarSearch{}, &found);
  if (!searched.ok()) return searched;
  const double s_star = found.slip;
  out->at_range_edge = found.at_range_edge;
  Sensitivity mid, lo, hi;
  Status st = sensitivity(e, load_N, s_star, beta, &mid);
  if (!st.ok()) return st;
  const bool outside = !e.range.contains(s_star, load_N);
  out->drawbar_N = {mid.drawbar_N, delta_sigma(mid.d_drawbar, e.covariance_si), outside};  // envelope theorem
  out->slip = {s_star, 0.0, outside};
  if (out->at_range_edge) return Status::Ok();
  st = sensitivity(e, load_N, s_star - kSlipStep, beta, &lo);
  if (st.ok()) st = sensitivity(e, load_N, s_star + kSlipStep, beta, &hi);
  if (!st.ok()) return st;
  const double curvature = (hi.drawbar_N - 2.0 * mid.drawbar_N + lo.drawbar_N) / (kSlipStep * kSlipStep);
  if (curvature < 0.0) {
    const Eigen::VectorXd ds = -(hi.d_drawbar - lo.d_drawbar) / (2.0 * kSlipStep) / curvature;
    out->slip.sigma = delta_sigma(ds, e.covariance_si);
  }
  return Status::Ok();
}

}  // namespace wtim::estimator
