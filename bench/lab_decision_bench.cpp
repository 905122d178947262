// The lab's decision rule over seeds (issue 15, item 8): how often
// `diagnose` recommends an effect that is not there, and finds one that is.
// Not a test: each run is a full diagnosis (8-13 s), the whole grid hours of
// CPU.  Resumable: every finished run is a line of --out, and a run already
// there is not repeated.
//   build/bin/bench_lab_decisions --list
//   build/bin/bench_lab_decisions --scenarios all|NAME,... --seeds A:B --out runs.csv
//   build/bin/bench_lab_decisions --summary runs.csv
// --explain prints each diagnosis's candidates on stderr.
// Scenarios (the synthetic truth of tests/lab/hidden_effect_cases.h, two
// trials of the grid each with a per-trial offset of N(0, 0.5 sigma) per
// channel, diagnosed from the perturbed baseline with 3 folds):
// - control_x0.5_all, control_x2_all, control_x0.5_drawbar, control_x2_drawbar:
//   no hidden effect, the stated sigma half or twice the truth on every
//   channel or on drawbar pull only.  Goal: a recommendation in <= 5 %.
// - <effect>_full, <effect>_half: the effect at the tests' amplitude and at
//   half of it (no half for an on/off effect).  Goal: found in >= 90 % and
//   >= 80 %.
// - two_effects: slip sinkage and drivetrain friction together; found when
//   two rounds recommend both.  Goal: >= 80 %.
// A diagnosis that throws (a baseline that cannot be scored) is recorded as
// "error": neither a recommendation nor a find.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hidden_effect_cases.h"
#include "wtim/lab/diagnose.h"

namespace {

using namespace wtim;
using namespace wtim::lab;

constexpr int kTrials = 2;
constexpr double kTrialOffset = 0.5;  // per-trial offset, in sigma

struct Scenario {
  std::string name;
  std::string expected;  ///< "" for the control; "a+b" for two effects
  double goal = 0.0;     ///< the rate of `expected` being recommended (control: of any recommendation, at most)
  std::function<std::string(unsigned seed)> run;  ///< the recommended effect(s), "" for none
};

/// --explain: each diagnosis's candidates on stderr (score, its SE against
/// the best, tied, plausible, and why not).
bool g_explain = false;

void explain(const DiagnoseResult& r) {
  std::fprintf(stderr, "  baseline cv %.3f; %s\n", r.baseline.cv_score, r.verdict.c_str());
  for (const ModelScore& c : r.candidates) {
    std::fprintf(stderr, "  %-20s ok %d cv %.3f se %.3f tied %d plausible %d %s\n", c.effect.c_str(), c.ok ? 1 : 0,
                 c.cv_score, c.cv_score_se, c.tied ? 1 : 0, c.plausible() ? 1 : 0, c.ok ? "" : c.error.c_str());
    for (const Implausibility& i : c.implausible) {
      std::fprintf(stderr, "      implausible %s = %g, not in %s\n", i.param.c_str(), i.value, i.range.c_str());
    }
  }
}

std::string recommended(const DiagnoseResult& r) {
  if (g_explain) explain(r);
  return r.recommended >= 0 ? r.candidates[static_cast<std::size_t>(r.recommended)].effect : "";
}

DiagnoseResult diagnose_case(const test::HiddenCase& k, const ModelConfig& truth,
                             const std::array<double, kNumChannels>& stated, unsigned seed) {
  const std::vector<estimator::FitSample> samples =
      test::synthesize_trials(truth, k.grid, k.sigma, kTrials, kTrialOffset, stated, seed);
  DiagnoseSettings st;
  st.folds = 3;
  st.seed = seed;
  return diagnose(test::perturbed(test::paper(k.config)), {}, samples, st);
}

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  const std::vector<test::HiddenCase> cases = test::hidden_effect_cases();
  const test::HiddenCase control = cases.front();  // FJS-1, wheel A, its noise and grid
  for (double factor : {0.5, 2.0}) {
    for (bool all : {true, false}) {
      std::array<double, kNumChannels> stated{1.0, 1.0, 1.0, 1.0};
      if (all) stated.fill(factor);
      else stated[static_cast<std::size_t>(Channel::kDrawbar)] = factor;
      char name[64];
      std::snprintf(name, sizeof name, "control_x%g_%s", factor, all ? "all" : "drawbar");
      out.push_back({name, "", 0.05, [control, stated](unsigned seed) {
                       return recommended(diagnose_case(control, test::paper(control.config), stated, seed));
                     }});
    }
  }
  for (const test::HiddenCase& k : cases) {
    for (double amplitude : {1.0, 0.5}) {
      if (amplitude < 1.0 && !k.scalable) continue;
      out.push_back({k.name + (amplitude < 1.0 ? "_half" : "_full"), k.hidden, amplitude < 1.0 ? 0.8 : 0.9,
                     [k, amplitude](unsigned seed) {
                       ModelConfig truth = test::paper(k.config);
                       k.add(&truth, amplitude);
                       return recommended(diagnose_case(k, truth, {1.0, 1.0, 1.0, 1.0}, seed));
                     }});
    }
  }
  out.push_back({"two_effects", "drivetrain_friction+slip_sinkage", 0.8, [cases](unsigned seed) {
                   const test::HiddenCase& a = cases[0];  // slip_sinkage, FJS-1
                   ModelConfig truth = test::paper(a.config);
                   a.add(&truth, 1.0);
                   truth.options.enable<DrivetrainFriction>();
                   truth.params[effect_param<DrivetrainFriction>(0)] = 0.3;
                   truth.params[effect_param<DrivetrainFriction>(1)] = 0.2;
                   const std::vector<estimator::FitSample> samples =
                       test::synthesize_trials(truth, a.grid, a.sigma, kTrials, kTrialOffset, {1.0, 1.0, 1.0, 1.0}, seed);
                   DiagnoseSettings st;
                   st.folds = 3;
                   st.seed = seed;
                   const DiagnoseResult r1 = diagnose(test::perturbed(test::paper(a.config)), {}, samples, st);
                   if (r1.recommended < 0) return std::string();
                   const ModelScore& first = r1.candidates[static_cast<std::size_t>(r1.recommended)];
                   DiagnoseSettings st2 = st;
                   st2.free_list.clear();
                   for (Param p : first.free) st2.free_list += std::string(st2.free_list.empty() ? "" : ",") + param_info(p).path;
                   const std::string second = recommended(diagnose(first.model, {}, samples, st2));
                   if (second.empty()) return first.effect;
                   return first.effect < second ? first.effect + "+" + second : second + "+" + first.effect;
                 }});
  return out;
}

/// (scenario, seed) -> recommended, from an --out file.
std::map<std::pair<std::string, unsigned>, std::string> read_runs(const std::string& path) {
  std::map<std::pair<std::string, unsigned>, std::string> runs;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string scenario, seed, rec;
    if (!std::getline(row, scenario, ',') || !std::getline(row, seed, ',')) continue;
    std::getline(row, rec, ',');
    runs[{scenario, static_cast<unsigned>(std::stoul(seed))}] = rec;
  }
  return runs;
}

int summary(const std::string& path) {
  const auto runs = read_runs(path);
  std::printf("| scenario | runs | expected | rate %% | goal | met |\n|---|---|---|---|---|---|\n");
  for (const Scenario& s : scenarios()) {
    int n = 0, hits = 0;
    for (const auto& [key, rec] : runs) {
      if (key.first != s.name) continue;
      ++n;
      hits += s.expected.empty() ? (rec.empty() || rec == "error" ? 0 : 1) : (rec == s.expected ? 1 : 0);
    }
    if (n == 0) continue;
    const double rate = static_cast<double>(hits) / n;
    const bool met = s.expected.empty() ? rate <= s.goal : rate >= s.goal;
    std::printf("| %s | %d | %s | %.1f | %s %.0f %% | %s |\n", s.name.c_str(), n,
                s.expected.empty() ? "none (false recommendations)" : s.expected.c_str(), 100.0 * rate,
                s.expected.empty() ? "<=" : ">=", 100.0 * s.goal, met ? "yes" : "no");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string which = "all", out, summary_of;
  unsigned first = 1, last = 21;
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--list") list = true;
    else if (a == "--explain") g_explain = true;
    else if (a == "--scenarios" && has_value) which = argv[++i];
    else if (a == "--out" && has_value) out = argv[++i];
    else if (a == "--summary" && has_value) summary_of = argv[++i];
    else if (a == "--seeds" && has_value && std::sscanf(argv[++i], "%u:%u", &first, &last) == 2) continue;
    else {
      std::fprintf(stderr, "usage: %s --list | --summary runs.csv | --scenarios all|NAME,... --seeds A:B --out runs.csv\n",
                   argv[0]);
      return 64;
    }
  }
  if (list) {
    for (const Scenario& s : scenarios()) std::printf("%s\n", s.name.c_str());
    return 0;
  }
  if (!summary_of.empty()) return summary(summary_of);
  if (out.empty()) {
    std::fprintf(stderr, "--out: the runs file (resumable) is required\n");
    return 64;
  }
  std::set<std::string> wanted;
  std::stringstream names(which);
  for (std::string n; std::getline(names, n, ',');) wanted.insert(n);
  const auto done = read_runs(out);
  const bool fresh = !std::ifstream(out).good();
  std::ofstream file(out, std::ios::app);
  if (!file) {
    std::fprintf(stderr, "--out: cannot write '%s'\n", out.c_str());
    return 1;
  }
  if (fresh) file << "scenario,seed,recommended,seconds\n";
  for (const Scenario& s : scenarios()) {
    if (!wanted.count("all") && !wanted.count(s.name)) continue;
    for (unsigned seed = first; seed < last; ++seed) {
      if (done.count({s.name, seed})) continue;
      const auto t0 = std::chrono::steady_clock::now();
      std::string rec;
      try {
        rec = s.run(seed);
      } catch (const std::exception& e) {  // a failed baseline is an outcome of the rule, counted as not found
        rec = "error";
        std::fprintf(stderr, "%s seed %u: %s\n", s.name.c_str(), seed, e.what());
      }
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      file << s.name << "," << seed << "," << rec << "," << secs << "\n" << std::flush;
      std::printf("%s seed %u: %s (%.1f s)\n", s.name.c_str(), seed, rec.empty() ? "none" : rec.c_str(), secs);
      std::fflush(stdout);
    }
  }
  return 0;
}
