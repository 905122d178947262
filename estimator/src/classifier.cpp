#include "wtim/estimator/classifier.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace wtim::estimator {

namespace {
/// Lower regularised gamma P(a, x) by its series (x < a + 1).
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 500 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
    term *= x / (a + n);
    sum += term;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

/// Upper regularised gamma Q(a, x) by Lentz's continued fraction (x >= a + 1).
double gamma_q_fraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = std::abs(d) < kTiny ? kTiny : d;
    c = b + an / c;
    c = std::abs(c) < kTiny ? kTiny : c;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

struct Scored {
  ClassMatch match;
  double log_likelihood;
};

bool score(const SoilClass& c, const FreeParameters& free, const Eigen::VectorXd& x, const Eigen::MatrixXd& cov,
           int min_dims, Scored* out) {
  std::vector<int> idx;
  std::vector<const SoilValue*> vals;
  for (int i = 0; i < free.size(); ++i) {
    if (const SoilValue* v = c.find(free.id(i))) {
      idx.push_back(i);
      vals.push_back(v);
    }
  }
  const int k = static_cast<int>(idx.size());
  if (k < min_dims) return false;
  Eigen::VectorXd diff(k);
  Eigen::MatrixXd s(k, k);
  for (int a = 0; a < k; ++a) {
    diff[a] = x[idx[static_cast<std::size_t>(a)]] - vals[static_cast<std::size_t>(a)]->value_si;
    for (int b = 0; b < k; ++b) s(a, b) = cov(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
    s(a, a) += vals[static_cast<std::size_t>(a)]->std_si * vals[static_cast<std::size_t>(a)]->std_si;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(s);
  if (llt.info() != Eigen::Success) return false;
  const double d2 = diff.dot(llt.solve(diff));
  const Eigen::MatrixXd l = llt.matrixL();
  double log_det = 0.0;
  for (int a = 0; a < k; ++a) log_det += 2.0 * std::log(l(a, a));
  out->match = ClassMatch{c.id, d2, k, chi2_survival(d2, k), 0.0};
  out->log_likelihood = -0.5 * (d2 + log_det + k * std::log(2.0 * kPi));
  return true;
}
}  // namespace

double chi2_survival(double x, int dof) {
  if (!(x > 0.0)) return 1.0;
  const double a = 0.5 * dof, hx = 0.5 * x;
  return hx < a + 1.0 ? 1.0 - gamma_p_series(a, hx) : gamma_q_fraction(a, hx);
}

Classification classify(const SoilLibrary& library, const FreeParameters& free, const Eigen::VectorXd& value_si,
                        const Eigen::MatrixXd& covariance_si, const ClassifierSettings& settings) {
  std::vector<Scored> scored;
  for (const SoilClass& c : library.classes()) {
    Scored s;
    if (score(c, free, value_si, covariance_si, settings.min_dims, &s)) scored.push_back(s);
  }
  Classification out;
  if (scored.empty()) return out;
  // Likelihoods are comparable only over the same dims: the probability is
  // shared among the classes that give the most free parameters; a class
  // that gives fewer keeps its distance and p-value, with probability 0.
  int dims = 0;
  for (const Scored& s : scored) dims = std::max(dims, s.match.dims);
  double best_ll = -1e300;
  for (const Scored& s : scored) {
    if (s.match.dims == dims) best_ll = std::max(best_ll, s.log_likelihood);
  }
  double total = 0.0;
  for (const Scored& s : scored) total += s.match.dims == dims ? std::exp(s.log_likelihood - best_ll) : 0.0;
  for (Scored& s : scored) {
    s.match.probability = s.match.dims == dims ? std::exp(s.log_likelihood - best_ll) / total : 0.0;
  }
  std::sort(scored.begin(), scored.end(),
            [](const Scored& a, const Scored& b) { return a.match.probability > b.match.probability; });
  for (const Scored& s : scored) out.ranked.push_back(s.match);
  for (const ClassMatch& m : out.ranked) {  // the most probable class inside the gate
    if (m.p_value >= settings.min_p_value) {
      out.id = m.id;
      out.confidence = m.probability;
      break;
    }
  }
  return out;
}

}  // namespace wtim::estimator
