// A linear model of known noise for the change detector's score test
// (score_test.h), driven as the online estimator drives it: a least-squares
// fit of the last 200 samples every 10 samples gives the reference, and each
// new sample's score is taken at the lagged reference's estimate.  For the
// unit tests (score_test_test.cpp) and the seed sweeps
// (score_test_statistics_test.cpp).
#pragma once

#include <cmath>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "wtim/estimator/change_detector.h"

namespace wtim::estimator::test_score {

constexpr double kDt_s = 0.1;
constexpr int kWindow = 200, kSolveEvery = 10, kK = 3, kChannels = 2;
/// The fit's Huber threshold, in stated sigmas (sample_cost.h).
constexpr double kHuber = 3.0;

using Design = Eigen::Matrix<double, kChannels, kK>;
using Theta = Eigen::Matrix<double, kK, 1>;

/// Two channels whose sensitivity to the three parameters varies with a slip
/// swept 0.05 -> 0.6 -> 0.05 every 20 s, as the estimator's drive
/// (sweep_drive.h): no single sample informs every parameter.
inline Design design_at(long i) {
  const double phase = std::fmod(static_cast<double>(i) / 200.0, 1.0);
  const double s = 0.05 + 0.55 * (phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase);
  Design a;
  a << 1.0, s, s * s, 0.5 * s, 1.0 - s, 1.0;
  return a;
}

using Channels = Eigen::Matrix<double, kChannels, 1>;

/// How y moves with a one-sigma input error (a slip error, input_noise.h):
/// little at low slip, where the output noise dominates, and more than it
/// at high slip.  Whitened, an input error stays a smaller part of a
/// sample's score than of its residual: the whitening down-weights the
/// direction it moves (at most a quarter of that direction's information).
inline Channels input_response_at(long i) {
  const double s = design_at(i)(0, 1);
  return Channels(3.0 * s, 2.0 * s);
}

struct Sample {
  Design a;
  Channels y;
  Channels input_response = Channels::Zero();  ///< stated: zero without input noise
};

/// y = A theta + noise: white or AR(1) Gaussian of scale `sigma` (in stated
/// sigmas), glitches of 10-50 sigma, and theta = step from `step_from` on.
/// With `input_noise`, a white input error of stated sigma enters through
/// input_response_at as well (the output's sigma still `sigma`).
struct Plant {
  double sigma = 1.0, rho = 0.0, glitch_rate = 0.0;
  bool input_noise = false;
  Theta step = Theta::Zero();
  long step_from = -1;
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
  std::uniform_real_distribution<double> unit{0.0, 1.0};
  Eigen::Matrix<double, kChannels, 1> state = Eigen::Matrix<double, kChannels, 1>::Zero();
  long n = 0;
  explicit Plant(unsigned seed) : rng(seed) {}
  Sample next() {
    Sample s;
    s.a = design_at(n);
    const Theta theta = step_from >= 0 && n >= step_from ? step : Theta::Zero();
    s.y = s.a * theta;
    for (int c = 0; c < kChannels; ++c) {
      state(c) = rho * state(c) + std::sqrt(1.0 - rho * rho) * gauss(rng);
      s.y(c) += sigma * state(c);
      if (unit(rng) < glitch_rate) s.y(c) += (unit(rng) < 0.5 ? -1 : 1) * sigma * (10.0 + 40.0 * unit(rng));
    }
    if (input_noise) {
      s.input_response = input_response_at(n);
      s.y += s.input_response * gauss(rng);
    }
    ++n;
    return s;
  }
};

/// A sample whitened by its stated covariance I + b b^T (b its input
/// response), as the estimator's (input_noise.h), and q, the whitened
/// output covariance L^-1 L^-T.
struct Whitened {
  Design a;
  Channels y;
  Eigen::Matrix<double, kChannels, kChannels> q;
};
inline Whitened whiten(const Sample& s) {
  using Square = Eigen::Matrix<double, kChannels, kChannels>;
  const Square sigma = Square::Identity() + s.input_response * s.input_response.transpose();
  const Square inv_l = sigma.llt().matrixL().solve(Square::Identity());
  return Whitened{inv_l * s.a, inv_l * s.y, inv_l * inv_l.transpose()};
}

/// The whitened residual prediction - measurement, Huber-clipped as the fit's.
inline Channels residual(const Whitened& s, const Theta& theta) {
  return (s.a * theta - s.y).cwiseMax(-kHuber).cwiseMin(kHuber);
}

struct DriveRun {
  long alarms = 0, score_alarms = 0, first_alarm = -1;
  std::uint64_t first_onset = 0;
};

/// A window's least-squares fit and what a reference takes from it: the
/// residuals for the exceedance count, the scores for the score test, and
/// the split of their covariance into output and input noise (score_test.h).
struct ReferenceWindow {
  using Square = Eigen::Matrix<double, kK, kK>;
  Square h = Square::Zero(), h_out = Square::Zero(), c = Square::Zero();
  Theta theta = Theta::Zero();
  std::vector<NormalisedResidual> residuals;
  std::vector<double> scores, diagonals, output_diagonals;

  explicit ReferenceWindow(const std::deque<Whitened>& window) {
    const std::size_t n = window.size();
    Theta b = Theta::Zero();
    diagonals.resize(n * kK);
    output_diagonals.resize(n * kK);
    for (std::size_t i = 0; i < n; ++i) {
      const Whitened& s = window[i];
      const Square output = s.a.transpose() * s.q * s.a;
      h += s.a.transpose() * s.a;
      h_out += output;
      b += s.a.transpose() * s.y;
      Theta::Map(diagonals.data() + i * kK) = (s.a.transpose() * s.a).diagonal();
      Theta::Map(output_diagonals.data() + i * kK) = output.diagonal();
    }
    theta = h.ldlt().solve(b);
    c = h.inverse();
    residuals.resize(n);
    scores.resize(n * kK);
    for (std::size_t i = 0; i < n; ++i) {
      const auto e = residual(window[i], theta);
      residuals[i].present = 0b11;
      for (int ch = 0; ch < kChannels; ++ch) residuals[i].r[static_cast<std::size_t>(ch)] = e(ch);
      Theta::Map(scores.data() + i * kK) = window[i].a.transpose() * e;
    }
  }
  /// `split` false: as without input noise, one factor for both parts.
  ScoreWindow view(bool split) const {
    ScoreWindow w{scores.data(), static_cast<int>(residuals.size()), kK, h.data(), c.data(), theta.data()};
    if (split) {
      w.output_information = h_out.data();
      w.information_diagonals = diagonals.data();
      w.output_diagonals = output_diagonals.data();
    }
    return w;
  }
};

inline void set_reference(const std::deque<Whitened>& window, bool split, ChangeDetector* d) {
  const ReferenceWindow r(window);
  d->set_reference(r.residuals.data(), static_cast<int>(r.residuals.size()), kK, kDt_s);
  d->set_reference_scores(r.view(split));
}

/// `split`: the score test is told each sample's output and input parts
/// (false: as without input noise, one factor for both).
inline DriveRun drive(Plant* plant, long samples, const ChangeSettings& settings, bool stop_at_first = false,
                      bool split = true) {
  ChangeDetector d;
  std::string error;
  EXPECT_TRUE(d.allocate(settings, kWindow, &error)) << error;
  std::deque<Whitened> window;
  DriveRun run;
  for (long i = 0; i < samples; ++i) {
    const Whitened s = whiten(plant->next());
    bool outlier = false;
    if (d.ready()) {
      NormalisedResidual nr;
      SampleScore score;
      nr.present = 0b11;
      const bool scored = d.score_ready();
      if (scored) {
        const Theta theta = Theta::Map(d.score_theta().data());
        const Channels raw = s.a * theta - s.y;
        for (int ch = 0; ch < kChannels; ++ch) nr.r[static_cast<std::size_t>(ch)] = raw(ch);
        score.score.head<kK>() = s.a.transpose() * residual(s, theta);
        score.information.topLeftCorner<kK, kK>() = s.a.transpose() * s.a;
        if (split) score.output_information.topLeftCorner<kK, kK>() = s.a.transpose() * s.q * s.a;
      }
      const std::uint64_t before = d.score_alarms();
      outlier = scored && d.outlier(nr);  // out of the score test and the window, as in the estimator
      if (scored && d.update(d.distance(nr), outlier ? nullptr : &score, static_cast<std::uint64_t>(i))) {
        ++run.alarms;
        run.score_alarms += static_cast<long>(d.score_alarms() - before);
        if (run.first_alarm < 0) {
          run.first_alarm = i;
          run.first_onset = d.onset();
        }
        if (stop_at_first) return run;
        d.reset();
        window.clear();
      }
    }
    if (!outlier) window.push_back(s);
    if (window.size() > static_cast<std::size_t>(kWindow)) window.pop_front();
    if (window.size() >= static_cast<std::size_t>(settings.min_reference) && i % kSolveEvery == 0)
      set_reference(window, split, &d);
  }
  return run;
}

inline ChangeSettings at_rate(double per_hour) {
  ChangeSettings s;
  s.false_alarms_per_hour = per_hour;
  return s;
}

}  // namespace wtim::estimator::test_score
