#include "wtim/lab/report_json.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace wtim::lab {

using nlohmann::json;

namespace {
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json channel_values(const std::array<double, kNumChannels>& v) {
  json o = json::object();
  for (std::size_t c = 0; c < kNumChannels; ++c) o[kChannelColumns[c]] = number_or_null(v[c]);
  return o;
}

json bins_json(const std::vector<BinStats>& bins) {
  json a = json::array();
  for (const BinStats& b : bins) {
    a.push_back({{"bin", b.label},
                 {"samples", b.samples},
                 {"rms", channel_json(b.channels, &ChannelStats::rms)},
                 {"rms_normalised", channel_json(b.channels, &ChannelStats::rms_normalised)}});
  }
  return a;
}
}  // namespace

json channel_json(const std::array<ChannelStats, kNumChannels>& stats, double ChannelStats::*field) {
  json o = json::object();
  for (std::size_t c = 0; c < kNumChannels; ++c) {
    o[kChannelColumns[c]] = stats[c].count > 0 ? json(stats[c].*field) : json(nullptr);
  }
  return o;
}

json analysis_json(const ResidualAnalysis& a) {
  json statuses = json::object();
  for (const auto& [name, n] : a.statuses) statuses[name] = n;
  json flags = json::object();
  for (const auto& [name, n] : a.data_flags) flags[name] = n;
  json structure = json::object();
  for (std::size_t c = 0; c < kNumChannels; ++c) {
    const ChannelStructure& s = a.structure[c];
    if (s.count == 0) continue;
    structure[kChannelColumns[c]] = {{"bias", s.bias},
                                     {"bias_sigmas", s.bias_z},
                                     {"trend_vs_slip_per_unit", s.slope_slip},
                                     {"trend_vs_slip_t", s.slope_slip_t},
                                     {"trend_vs_slip_angle_per_rad", s.slope_angle},
                                     {"trend_vs_slip_angle_t", s.slope_angle_t},
                                     {"heteroscedasticity_ratio", s.heteroscedasticity},
                                     {"heteroscedasticity_t", s.heteroscedasticity_t},
                                     {"rms_over_sigma", s.rms_normalised},
                                     {"findings", s.findings}};
  }
  json by_angle = json::array();
  for (const auto& [angle, r2] : a.r2.by_slip_angle_deg) {
    by_angle.push_back({{"slip_angle_deg", angle}, {"r2", channel_values(r2)}});
  }
  return {{"samples", a.samples},
          {"evaluated", a.evaluated},
          {"statuses", statuses},
          {"data_flags", flags},
          {"rms", channel_json(a.overall, &ChannelStats::rms)},
          {"rms_normalised", channel_json(a.overall, &ChannelStats::rms_normalised)},
          {"sigma", channel_json(a.overall, &ChannelStats::sigma)},
          {"r2", channel_values(a.r2.overall)},
          {"r2_by_slip_angle", by_angle},
          {"by_regime",
           {{"slip", bins_json(a.by_slip)},
            {"slip_angle", bins_json(a.by_slip_angle)},
            {"load", bins_json(a.by_load)},
            {"direction", bins_json(a.by_direction)}}},
          {"structure", structure}};
}

json params_json(const ModelConfig& m, const std::vector<Param>& ids) {
  json o = json::object();
  for (Param id : ids) o[param_info(id).path] = config_value(m.params, id);
  return o;
}

json diagnose_json(const DiagnoseResult& r) {
  auto model_json = [](const ModelScore& s) {
    json cv = json::object();
    for (std::size_t c = 0; c < kNumChannels; ++c) cv[kChannelColumns[c]] = s.cv_rms[c];
    const LabEffect* e = find_effect(s.effect);
    json o = {{"effect", s.effect},   {"ok", s.ok},         {"cv_rms", cv},
              {"cv_score", s.cv_score}, {"cv_failed_samples", s.cv_failed}, {"chi2", s.chi2},
              {"aic", s.aic},         {"bic", s.bic},       {"free", params_json(s.model, s.free)},
              {"seconds", s.seconds}};
    if (!s.ok) o["error"] = s.error;
    // One sigma of each free parameter, in config units, from the full-data fit.
    json free_std = json::object();
    for (std::size_t i = 0; i < s.free.size() && static_cast<Eigen::Index>(i) < s.covariance_si.rows(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      free_std[param_info(s.free[i]).path] = std::sqrt(std::max(s.covariance_si(k, k), 0.0)) / param_info(s.free[i]).config_to_si;
    }
    o["free_std"] = free_std;
    o["failed"] = !s.ok;
    o["plausible"] = s.ok && s.plausible();
    json implausible = json::array();
    for (const Implausibility& i : s.implausible) {
      json one = {{"param", i.param}, {"range", i.range}};
      one["value"] = i.param == "soil" ? json(nullptr) : json(i.value);
      implausible.push_back(one);
    }
    o["implausible"] = implausible;
    o["cv_score_se"] = s.cv_score_se;
    o["cv_score_se_vs_baseline"] = s.cv_score_se_vs_baseline;
    o["tied"] = s.tied;
    if (e) {
      o["acts_on"] = e->acts_on;
      o["switched_by"] = e->switched_by;
      o["description"] = e->description;
      o["source"] = e->source;
    }
    return o;
  };
  json candidates = json::array();
  for (const ModelScore& s : r.candidates) {
    json c = model_json(s);
    c["delta_cv_score"] = s.cv_score - r.baseline.cv_score;
    c["delta_bic"] = s.bic - r.baseline.bic;
    candidates.push_back(c);
  }
  json baseline = analysis_json(r.baseline_analysis);
  baseline["fit"] = model_json(r.baseline);
  json after = analysis_json(r.after_analysis);
  after["effect"] = r.recommended >= 0 ? json(r.candidates[static_cast<std::size_t>(r.recommended)].effect)
                                       : json(nullptr);
  if (r.recommended >= 0) after["fit"] = model_json(r.candidates[static_cast<std::size_t>(r.recommended)]);
  json by_channel = json::object();
  json sigma = json::object();
  for (std::size_t c = 0; c < kNumChannels; ++c) {
    const ChannelVerdict& v = r.by_channel[c];
    if (v.measured) {
      by_channel[kChannelColumns[c]] = {{"best", v.best},
                                        {"baseline_cv_score", v.baseline_cv_rms},
                                        {"best_cv_score", v.best_cv_rms},
                                        {"improvement", v.improvement},
                                        {"se", v.se},
                                        {"verdict", v.words}};
    }
    if (r.sigma_source[c] != ScoringSigmaSource::kNone) {
      sigma[kChannelColumns[c]] = {{"source", scoring_sigma_source_name(r.sigma_source[c])},
                                   {"sigma", r.scoring_sigma[c] > 0.0 ? json(r.scoring_sigma[c]) : json("per sample")}};
    }
  }
  json decisive = json::array();
  for (const DecisivePoint& p : r.decisive_points) {
    decisive.push_back({{"slip", p.slip},
                        {"slip_angle_deg", p.slip_angle_deg},
                        {"load_N", p.load_N},
                        {"channel", p.channel},
                        {"separation_sigma", p.separation_sigma}});
  }
  return {{"samples", r.samples},
          {"groups", r.groups},
          {"baseline", baseline},
          {"candidates", candidates},
          {"recommended", after["effect"]},
          {"tied", r.tied},
          {"decisive_points", decisive},
          {"verdict", r.verdict},
          {"verdict_by_channel", by_channel},
          {"scoring_sigma", sigma},
          {"after", after}};
}

void print_error_table(std::ostream& out, const ResidualAnalysis& a) {
  out << "samples " << a.samples << ", evaluated " << a.evaluated;
  for (const auto& [name, n] : a.statuses) {
    if (name != "ok") out << ", " << name << " " << n;
  }
  for (const auto& [name, n] : a.data_flags) out << ", " << name << " " << n;
  out << "\n";
  auto row = [&out](const std::string& label, int samples, const std::array<ChannelStats, kNumChannels>& ch) {
    out << std::left << std::setw(32) << label << std::right << std::setw(6) << samples;
    for (const ChannelStats& s : ch) {
      if (s.count == 0) {
        out << std::setw(24) << "-";
      } else {
        std::ostringstream cell;
        cell << std::setprecision(4) << s.rms << " (" << std::setprecision(3) << s.rms_normalised << "s)";
        out << std::setw(24) << cell.str();
      }
    }
    out << "\n";
  };
  out << std::left << std::setw(32) << "regime" << std::right << std::setw(6) << "n";
  for (const char* c : kChannelColumns) out << std::setw(24) << (std::string("rms ") + c);
  out << "\n";
  row("all", a.evaluated, a.overall);
  for (const std::vector<BinStats>* bins : {&a.by_direction, &a.by_slip, &a.by_slip_angle, &a.by_load}) {
    for (const BinStats& b : *bins) {
      if (b.samples > 0) row(b.label, b.samples, b.channels);
    }
  }
  out << std::left << std::setw(38) << "R^2 (eq 44, sigma-weighted)";
  for (double v : a.r2.overall) {
    std::ostringstream cell;
    if (std::isfinite(v)) {
      cell << std::setprecision(4) << v;
    } else {
      cell << "-";
    }
    out << std::right << std::setw(24) << cell.str();
  }
  out << "\n(s = RMS / sigma; 1 is the noise level)\n";
  for (const ChannelStructure& s : a.structure) {
    for (const std::string& f : s.findings) out << "  finding: " << f << "\n";
  }
}

}  // namespace wtim::lab
