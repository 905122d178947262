#include "wtim/estimator/classifier.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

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

/// What the data alone say about the free parameters, in canonical form: the
/// log-likelihood is h^T theta - theta^T J theta / 2 + const, J positive
/// semi-definite.  Without a fit prior the estimate is taken as the
/// likelihood (J = P^-1, h = J x); with one, its information is taken out
/// (J = P^-1 - Lambda_prior, h = P^-1 x - Lambda_prior mu): the class's own
/// spread takes the prior's place, and a direction the data never informed
/// (an estimate that is its prior) then carries no weight, instead of the
/// prior's centre being scored as a measurement.  Directions where an
/// inflated covariance (residual-scaled, sandwich) makes J negative carry
/// none either.  Worked in units of each parameter's posterior sigma, so that
/// the clipping threshold does not mix Pa with radians.
struct Likelihood {
  Eigen::MatrixXd J;      ///< in units of `scale`
  Eigen::VectorXd h;      ///< in units of `scale`
  Eigen::VectorXd scale;  ///< [SI] each parameter's unit here: its posterior sigma
};

/// Information below this is none.  Every matrix given to psd_part is in
/// units where 1 is a sigma's worth (the posterior's, or the class's spread),
/// so the threshold is absolute: a billionth of a sigma's information.
constexpr double kNoInformation = 1e-9;
/// Rounding in an eigen-decomposition, relative to the largest eigenvalue.
constexpr double kEigenRounding = 64.0 * 2.220446049250313e-16;

/// A symmetric matrix with its negative and zero eigenvalues set to zero, and
/// its pseudo-inverse (Eigen has no PSD projection).
void psd_part(const Eigen::MatrixXd& m, Eigen::MatrixXd* positive, Eigen::MatrixXd* pseudo_inverse, int* rank) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  const Eigen::VectorXd& d = eig.eigenvalues();
  const double tol = std::max(kNoInformation, kEigenRounding * d.cwiseAbs().maxCoeff());
  Eigen::VectorXd kept = Eigen::VectorXd::Zero(d.size()), inv = Eigen::VectorXd::Zero(d.size());
  *rank = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d[i] > tol) {
      kept[i] = d[i], inv[i] = 1.0 / d[i];
      ++*rank;
    }
  }
  const Eigen::MatrixXd& v = eig.eigenvectors();
  *positive = v * kept.asDiagonal() * v.transpose();
  if (pseudo_inverse != nullptr) *pseudo_inverse = v * inv.asDiagonal() * v.transpose();
}

bool data_likelihood(const Eigen::VectorXd& x, const Eigen::MatrixXd& cov, const Prior* fit_prior, Likelihood* out) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd scale(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(cov(i, i) > 0.0) || !std::isfinite(cov(i, i))) return false;
    scale[i] = std::sqrt(cov(i, i));
  }
  const Eigen::MatrixXd p = scale.asDiagonal().inverse() * cov * scale.asDiagonal().inverse();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(p);
  if (ldlt.info() != Eigen::Success) return false;
  Eigen::MatrixXd j = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  j = 0.5 * (j + j.transpose());
  const Eigen::VectorXd xs = x.cwiseQuotient(scale);
  Eigen::VectorXd h = j * xs;
  if (fit_prior != nullptr) {
    // The prior's information in the scaled coordinates (S Lambda S), and its
    // part of h (S Lambda mu); a parameter without a prior has none.
    const Eigen::MatrixXd lambda = prior_information(*fit_prior, static_cast<int>(n));
    Eigen::VectorXd mean(n);
    for (Eigen::Index i = 0; i < n; ++i) mean[i] = fit_prior->mean_si[static_cast<std::size_t>(i)];
    j -= scale.asDiagonal() * lambda * scale.asDiagonal();
    h -= scale.asDiagonal() * (lambda * mean);
  }
  Eigen::MatrixXd jp, jinv;
  int rank = 0;
  psd_part(j, &jp, &jinv, &rank);
  // h restricted to J's range: the part of the information that survived.
  const Eigen::VectorXd hp = jp * (jinv * h);
  out->J = jp;
  out->h = hp;
  out->scale = scale;
  return true;
}

/// The likelihood marginalised onto the parameters `idx` (Schur complement,
/// with a pseudo-inverse: the others may be uninformed).
Likelihood marginal(const Likelihood& l, const std::vector<int>& idx) {
  const int n = static_cast<int>(l.h.size());
  std::vector<int> rest;
  for (int i = 0; i < n; ++i) {
    if (std::find(idx.begin(), idx.end(), i) == idx.end()) rest.push_back(i);
  }
  const auto block = [&](const std::vector<int>& r, const std::vector<int>& c) {
    Eigen::MatrixXd m(r.size(), c.size());
    for (std::size_t a = 0; a < r.size(); ++a)
      for (std::size_t b = 0; b < c.size(); ++b) m(a, b) = l.J(r[a], c[b]);
    return m;
  };
  const auto part = [&](const Eigen::VectorXd& x, const std::vector<int>& r) {
    Eigen::VectorXd v(r.size());
    for (std::size_t a = 0; a < r.size(); ++a) v[a] = x[r[a]];
    return v;
  };
  Likelihood m{block(idx, idx), part(l.h, idx), part(l.scale, idx)};
  if (!rest.empty()) {
    Eigen::MatrixXd jbb, jbb_inv;
    int rank = 0;
    psd_part(block(rest, rest), &jbb, &jbb_inv, &rank);
    const Eigen::MatrixXd jab = block(idx, rest);
    m.J -= jab * jbb_inv * jab.transpose();
    m.h -= jab * jbb_inv * part(l.h, rest);
  }
  return m;
}

bool score(const SoilClass& c, const FreeParameters& free, const Likelihood& like, int min_dims, Scored* out) {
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
  const Likelihood m = marginal(like, idx);
  // The class's values as a Gaussian N(mu, S), S diagonal, against the
  // likelihood (J, h), both in units of the class's sigmas, where S = I.
  // An isotropic S keeps J's eigenvectors V: along each informed one (D_i >
  // 0) the data say y_i = (V^T h)_i / D_i with variance 1 / D_i, the class
  // (V^T mu)_i with variance 1, independently.  So d^2 = sum (y_i -
  // (V^T mu)_i)^2 D_i / (1 + D_i) and |I + S J| = prod (1 + D_i), with no
  // difference of large numbers (an estimate 1e-5 sigma wide, far out,
  // would lose d^2 to rounding in mu^T mu + h^T J^+ h - b^T A^-1 b).
  Eigen::VectorXd mu(k), f(k);
  for (int a = 0; a < k; ++a) {
    const SoilValue& v = *vals[static_cast<std::size_t>(a)];
    if (!(v.std_si > 0.0)) return false;
    mu[a] = v.value_si / v.std_si;
    f[a] = v.std_si / m.scale[a];
  }
  const Eigen::MatrixXd j = f.asDiagonal() * m.J * f.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(j);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::VectorXd& d = eig.eigenvalues();
  const Eigen::VectorXd vh = eig.eigenvectors().transpose() * f.cwiseProduct(m.h);
  const Eigen::VectorXd vmu = eig.eigenvectors().transpose() * mu;
  const double tol = std::max(kNoInformation, kEigenRounding * d.cwiseAbs().maxCoeff());
  double d2 = 0.0, log_det_a = 0.0;
  int rank = 0;
  for (int i = 0; i < k; ++i) {
    if (!(d[i] > tol)) continue;
    const double e = vh[i] / d[i] - vmu[i];
    d2 += e * e * d[i] / (1.0 + d[i]);
    log_det_a += std::log1p(d[i]);
    ++rank;
  }
  // dof: the directions the data informed (none: every class fits equally).
  out->match = ClassMatch{c.id, d2, k, rank > 0 ? chi2_survival(d2, rank) : 1.0, 0.0};
  out->match.informed_dims = rank;
  out->log_likelihood = -0.5 * (d2 + log_det_a);
  return true;
}
}  // namespace

double chi2_survival(double x, int dof) {
  if (!(x > 0.0)) return 1.0;
  const double a = 0.5 * dof, hx = 0.5 * x;
  return hx < a + 1.0 ? 1.0 - gamma_p_series(a, hx) : gamma_q_fraction(a, hx);
}

Classification classify(const SoilLibrary& library, const FreeParameters& free, const Eigen::VectorXd& value_si,
                        const Eigen::MatrixXd& covariance_si, const Prior* fit_prior,
                        const ClassifierSettings& settings) {
  Classification out;
  Likelihood like;
  if (!data_likelihood(value_si, covariance_si.topLeftCorner(value_si.size(), value_si.size()), fit_prior, &like)) {
    return out;
  }
  std::vector<Scored> scored;
  for (const SoilClass& c : library.classes()) {
    Scored s;
    if (score(c, free, like, settings.min_dims, &s)) scored.push_back(s);
  }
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
