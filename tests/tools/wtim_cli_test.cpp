// The `wtim` command line as users and other tools call it: the JSON and CSV
// contract, exit codes, and errors that name the flag, key or field.
#include <gtest/gtest.h>

#include <array>
#include <regex>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "text_file.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/io/provenance.h"

namespace wtim {
namespace {

struct CliRun {
  int exit_code;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

CliRun wtim(const std::string& args) {
  // One file per call: ctest -j runs the tests of this executable in parallel.
  static int calls = 0;
  const std::string err_file = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test." + std::to_string(getpid()) + "." +
                               std::to_string(++calls) + ".stderr";
  const std::string cmd = std::string(WTIM_BINARY_DIR) + "/bin/wtim " + args + " 2>" + err_file;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int status = pclose(p);
  std::ifstream e(err_file);
  std::stringstream err;
  err << e.rdbuf();
  std::remove(err_file.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err.str()};
}

const std::string kWheelA = std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml";

TEST(WtimEval, ByLoadPrintsTheContractFieldsAndCarriesTheLoad) {
  const CliRun r = wtim("eval --config " + kWheelA + " --load 64.68 --slip 0.3 --slip-angle 8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* f : {"Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm", "torque_Nm", "sinkage_m", "theta_f_rad",
                        "theta_r_rad", "theta_m_rad", "slip", "status"}) {
    EXPECT_TRUE(j.contains(f)) << f;
  }
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["Fz_N"].get<double>(), 64.68, 1e-6);
  EXPECT_NEAR(j["torque_Nm"].get<double>(), -j["My_Nm"].get<double>(), 1e-12);
  EXPECT_GT(j["Fy_N"].get<double>(), 0.0);  // beta > 0 gives F_y > 0
  EXPECT_NEAR(j["slip"].get<double>(), 0.3, 1e-12);
}

TEST(WtimEval, BySinkageAgreesWithTheEquilibrium) {
  const nlohmann::json by_load =
      nlohmann::json::parse(wtim("eval --config " + kWheelA + " --load 64.68 --slip 0.2").out);
  const CliRun r = wtim("eval --config " + kWheelA + " --sinkage " +
                        std::to_string(by_load["sinkage_m"].get<double>()) + " --slip 0.2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["Fz_N"].get<double>(), 64.68, 1e-3);
}

TEST(WtimEval, ModelFailureIsAStatusNamingTheField) {
  const CliRun r = wtim("eval --config " + kWheelA + " --sinkage 0.2 --slip 0.3");
  EXPECT_EQ(r.exit_code, 2);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "sinkage_beyond_radius");
  EXPECT_EQ(j["field"], "sinkage_m");
  EXPECT_TRUE(j["Fx_N"].is_null());
  const nlohmann::json heavy = nlohmann::json::parse(wtim("eval --config " + kWheelA + " --load 1e7").out);
  EXPECT_EQ(heavy["status"], "cannot_carry_load");
  const nlohmann::json slip = nlohmann::json::parse(wtim("eval --config " + kWheelA + " --load 60 --slip 2").out);
  EXPECT_EQ(slip["field"], "slip");
}

TEST(WtimEval, BadFlagsAndConfigsAreNamed) {
  const CliRun no_mode = wtim("eval --config " + kWheelA);
  EXPECT_NE(no_mode.exit_code, 0);
  EXPECT_NE(no_mode.err.find("--load or --sinkage"), std::string::npos) << no_mode.err;
  const CliRun bad_number = wtim("eval --config " + kWheelA + " --load abc");
  EXPECT_NE(bad_number.exit_code, 0);
  EXPECT_NE(bad_number.err.find("--load"), std::string::npos) << bad_number.err;
  const CliRun both = wtim("eval --config " + kWheelA + " --load 60 --sinkage 0.01");
  EXPECT_NE(both.exit_code, 0);
  const std::string bad_cfg = std::string(WTIM_BINARY_DIR) + "/wtim_cli_bad.toml";
  std::ofstream(bad_cfg) << "[soil]\ncohesion = 1\n";
  const CliRun cfg = wtim("eval --config " + bad_cfg + " --load 60");
  EXPECT_EQ(cfg.exit_code, 3);
  EXPECT_NE(cfg.err.find("key 'wheel.radius' is required but missing"), std::string::npos) << cfg.err;
}

TEST(WtimSweep, OneRowPerPointWithTheEvalFields) {
  const CliRun r = wtim("sweep --config " + kWheelA + " --load 50,64.68 --slip 0:0.8:0.2 --slip-angle 0,8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("slip,slip_angle_deg,load_N,Fx_N,Fy_N,Fz_N,", 0), 0u) << header;
  EXPECT_EQ(header.find("slip", 1), header.find("slip_angle_deg")) << "a second slip column (pandas: slip.1): " << header;
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 2 * 2 * 5);
  const CliRun bad = wtim("sweep --config " + kWheelA + " --load 60 --slip 0:0.8");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--slip"), std::string::npos) << bad.err;
}

TEST(WtimSweep, AsMeasurementsFeedsTheMeasurementReaderWithStatedNoise) {
  const CliRun r = wtim("sweep --config " + kWheelA +
                        " --load 64.68 --slip 0.05:0.8:0.05 --slip-angle 0 --as-measurements --drawbar-sigma 0.5 "
                        "--torque-sigma 0.02 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  const MeasurementTable t = parse_measurement_csv(in, "sweep");
  ASSERT_EQ(t.rows.size(), 16u);
  EXPECT_TRUE(t.rejected.empty());
  const CliRun clean = wtim("sweep --config " + kWheelA + " --load 64.68 --slip 0.05:0.8:0.05 --slip-angle 0");
  std::istringstream cin(clean.out);
  std::string line;
  std::getline(cin, line);
  double sum_sq = 0;
  for (const Measurement& m : t.rows) {
    std::getline(cin, line);
    const double fx = std::stod(line.substr(line.find(',', line.find(',', line.find(',') + 1) + 1) + 1));
    sum_sq += (*m.channel(Channel::kDrawbar) - fx) * (*m.channel(Channel::kDrawbar) - fx);
    EXPECT_EQ(*m.sigma[static_cast<int>(Channel::kDrawbar)], 0.5);
    EXPECT_TRUE(m.omega_rad_s.has_value());
  }
  const double rms = std::sqrt(sum_sq / t.rows.size());
  EXPECT_GT(rms, 0.2);  // the noise is there, at about the stated sigma
  EXPECT_LT(rms, 0.9);
  // Same seed, same data.
  EXPECT_EQ(wtim("sweep --config " + kWheelA +
                 " --load 64.68 --slip 0.05:0.8:0.05 --slip-angle 0 --as-measurements --drawbar-sigma 0.5 "
                 "--torque-sigma 0.02 --seed 3")
                .out,
            r.out);
}

TEST(WtimSweep, ChannelsChooseTheMeasuredColumns) {
  const CliRun r =
      wtim("sweep --config " + kWheelA +
           " --load 64.68 --slip 0.1:0.3:0.1 --as-measurements --channels drawbar,torque --drawbar-sigma 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string header = r.out.substr(0, r.out.find('\n'));
  EXPECT_NE(header.find("drawbar_N"), std::string::npos) << header;
  EXPECT_NE(header.find("torque_Nm"), std::string::npos) << header;
  EXPECT_EQ(header.find("lateral_N"), std::string::npos) << header;
  EXPECT_EQ(header.find("sinkage_m"), std::string::npos) << header;
  const CliRun bad = wtim("sweep --config " + kWheelA + " --load 64.68 --slip 0.1 --as-measurements --channels mud");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--channels"), std::string::npos) << bad.err;
}

TEST(WtimSweep, MeasurementsIncludeMeasurementModelEffects) {
  const std::string cfg = std::string(WTIM_BINARY_DIR) + "/wtim_cli_friction.toml";
  std::ofstream(cfg) << ::wtim::test::read_text_file(kWheelA) << "\n[effects.drivetrain_friction]\ncoulomb_Nm = 0.5\n";
  const std::string args = " --load 64.68 --slip 0.1:0.5:0.2 --as-measurements --channels torque";
  std::istringstream with_out(wtim("sweep --config " + cfg + args).out);
  std::istringstream base_out(wtim("sweep --config " + kWheelA + args).out);
  const MeasurementTable with = parse_measurement_csv(with_out, "with");
  const MeasurementTable base = parse_measurement_csv(base_out, "base");
  ASSERT_EQ(with.rows.size(), 3u);
  ASSERT_EQ(base.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {  // driving: omega > 0, so + T_c
    EXPECT_NEAR(*with.rows[i].channel(Channel::kTorque) - *base.rows[i].channel(Channel::kTorque), 0.5, 1e-9);
  }
}

/// A measurement CSV from the model itself, in the build tree.
std::string synthetic_csv(const std::string& name) {
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test." + name + ".csv";
  const CliRun r = wtim("sweep --config " + kWheelA +
                        " --load 50,80 --slip 0.05:0.8:0.05 --as-measurements --drawbar-sigma 0.5 --torque-sigma 0.02 "
                        "--seed 5");
  std::ofstream(path) << r.out;
  return path;
}

// Issue 14, item 7: every output path and value is checked before the work.
TEST(WtimFit, AnUnwritableOutputFailsBeforeTheFitNamingThePath) {
  const CliRun r = wtim("fit --config " + kWheelA + " --data " + synthetic_csv("output") +
                        " --output /nonexistent/x.json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/x.json"), std::string::npos) << r.err;
}

TEST(WtimDiagnose, AnUnwritableOutFolderFailsBeforeAnyFit) {
  // A folder below a regular file cannot be created, even by root.
  const std::string out = std::string(WTIM_SOURCE_DIR) + "/README.md/report";
  const CliRun r = wtim("diagnose --config " + kWheelA + " --data " + synthetic_csv("diag_out") + " --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "no fit ran, no JSON: " << r.out.substr(0, 200);
}

/// True when no number in `j` (recursively) is NaN or infinite, and no
/// string reads "nan" or "inf" as a word (issue 14, item 9).
bool all_finite(const nlohmann::json& j, std::string* where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return (*where = j.dump(), false);
  if (j.is_string()) {
    static const std::regex word(R"(\b(nan|inf|-nan|-inf)\b)", std::regex::icase);
    if (std::regex_search(j.get<std::string>(), word)) return (*where = j.get<std::string>(), false);
  }
  if (j.is_structured()) {
    for (const auto& item : j) {
      if (!all_finite(item, where)) return false;
    }
  }
  return true;
}

// Exact data (no noise at all) once made diagnose's verdict read "nan".
TEST(WtimDiagnose, ExactDataGiveFiniteNumbersAndAVerdictInWords) {
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.exact.csv";
  std::ofstream(path) << wtim("sweep --config " + kWheelA + " --load 50,70 --slip 0:0.6:0.1 --as-measurements").out;
  const CliRun r = wtim("diagnose --config " + kWheelA + " --data " + path + " --folds 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::string where;
  EXPECT_TRUE(all_finite(j, &where)) << where;
  const CliRun c = wtim("compare --config " + kWheelA + " --data " + path + " --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(all_finite(nlohmann::json::parse(c.out), &where)) << where;
}

TEST(WtimDiagnose, AStatedSmoothWheelRulesOutTheLugsWithANote) {
  // [hardware] smooth_wheel = true: grousers is not tried, the notes say why,
  // and asking for it anyway is a contradiction named with both.  Every other
  // tool reads the same config (fit here).
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.smooth.csv";
  std::ofstream(path) << wtim("sweep --config " + kWheelA + " --load 50,70 --slip 0:0.6:0.1 --as-measurements").out;
  const std::string config = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.smooth.toml";
  std::ofstream(config) << ::wtim::test::read_text_file(kWheelA) << "\n[hardware]\nsmooth_wheel = true\n";
  const CliRun r = wtim("diagnose --config " + config + " --data " + path + " --folds 2 --quiet --candidates grousers,sidewalls");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("hardware.smooth_wheel"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("grousers"), std::string::npos) << r.err;
  const CliRun d = wtim("diagnose --config " + config + " --data " + path + " --folds 2 --quiet --candidates sidewalls");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const nlohmann::json j = nlohmann::json::parse(d.out);
  ASSERT_EQ(j["excluded_by_hardware"].size(), 1u);
  EXPECT_EQ(j["excluded_by_hardware"][0]["effect"], "grousers");
  EXPECT_EQ(j["excluded_by_hardware"][0]["fact"], "hardware.smooth_wheel");
  bool noted = false;
  for (const auto& n : j["notes"]) noted = noted || n.get<std::string>().find("grousers not tried") != std::string::npos;
  EXPECT_TRUE(noted) << j["notes"].dump();
  for (const auto& c : j["candidates"]) EXPECT_NE(c["effect"], "grousers");
  EXPECT_EQ(wtim("fit --config " + config + " --data " + path).exit_code, 0);
}

// Issue 15, item 3: the soil of a reference fit (another wheel on the same
// soil) as the prior, with its covariance; a bad reference is named.
TEST(WtimDiagnose, AReferenceFitsSoilAndCovarianceAreThePrior) {
  const std::string data = synthetic_csv("reference");
  const std::string fit_json = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.reference.json";
  const CliRun f = wtim("fit --config " + kWheelA + " --data " + data + " --quiet --output " + fit_json);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const nlohmann::json reference = nlohmann::json::parse(::wtim::test::read_text_file(fit_json));
  const CliRun d = wtim("diagnose --config " + kWheelA + " --data " + data + " --folds 2 --quiet --candidates sidewalls " +
                        "--reference " + fit_json);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const nlohmann::json j = nlohmann::json::parse(d.out);
  bool noted = false;
  for (const auto& n : j["notes"]) noted = noted || n.get<std::string>().find("reference fit") != std::string::npos;
  EXPECT_TRUE(noted) << j["notes"].dump();
  // The same data again, now with their own soil as the prior: the baseline's
  // sigma can only shrink (by about 1/sqrt(2): two equal informations).
  constexpr double kSqrtHalf = 0.7071, kTolerance = 0.05;
  for (const auto& [path, sd] : j["baseline"]["fit"]["free_std"].items()) {
    const double ref = reference["params"][path]["std"].get<double>();
    EXPECT_NEAR(sd.get<double>() / ref, kSqrtHalf, kTolerance) << path;
  }
  const std::string bad = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.bad_reference.json";
  std::ofstream(bad) << R"({"free": ["soil.nonsense"], "params": {}, "correlation": [[1.0]]})";
  const CliRun e = wtim("diagnose --config " + kWheelA + " --data " + data + " --quiet --reference " + bad);
  EXPECT_NE(e.exit_code, 0);
  EXPECT_NE(e.err.find("--reference"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("soil.nonsense"), std::string::npos) << e.err;
}

/// Wheel B's (lugged, r 100 mm) sweep on the same FJS-1 soil as synthetic_csv's wheel A.
std::string wheel_b_csv(const std::string& name) {
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test." + name + ".b.csv";
  const CliRun r = wtim("sweep --config " + std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_b.toml" +
                        " --load 50,80 --slip 0.05:0.8:0.05 --as-measurements --drawbar-sigma 0.5 --torque-sigma 0.02 "
                        "--seed 6");
  std::ofstream(path) << r.out;
  return path;
}

const std::string kWheelB = std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_b.toml";

// Issue 15, item 3: one soil for two wheels.  The top level reads as a fit
// of the shared parameters, so that it serves as a --reference.
TEST(WtimFit, SeveralDatasetsShareTheSoilAndEachKeepsItsOwnFit) {
  const std::string a = synthetic_csv("joint_a"), b = wheel_b_csv("joint");
  const std::string out = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.joint.json";
  const CliRun r = wtim("fit --config " + kWheelA + " --data " + a + " --config " + kWheelB + " --data " + b +
                        " --free c,phi,K,wheel.grouser_height --shared 'soil.*' --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("agree on the shared parameters"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(::wtim::test::read_text_file(out));
  EXPECT_FALSE(j["failed"].get<bool>());
  EXPECT_EQ(j["free"], nlohmann::json({"soil.cohesion", "soil.friction_angle_deg", "soil.shear_modulus"}));
  EXPECT_EQ(j["correlation"].size(), 3u);
  EXPECT_EQ(j["joint_vector"]["names"].size(), 5u);  // three shared, a grouser height per wheel
  ASSERT_EQ(j["datasets"].size(), 2u);
  // Wheel B's lugs are 8 mm; wheel A has none (its estimate sits near 0).
  const nlohmann::json& hb = j["datasets"][1]["params"]["wheel.grouser_height"];
  EXPECT_NEAR(hb["value"].get<double>(), 0.008, 4 * hb["std"].get<double>()) << hb.dump();
  EXPECT_LT(j["datasets"][0]["params"]["wheel.grouser_height"]["value"].get<double>(), 0.002);
  for (const auto& d : j["datasets"]) {
    EXPECT_TRUE(d["alone"].contains("params")) << d.dump().substr(0, 200);
    EXPECT_TRUE(d["provenance"]["data"][0]["sha256"].is_string());
  }
  EXPECT_TRUE(j["agreement"]["agree"].get<bool>()) << j["agreement"].dump();
  EXPECT_EQ(j["agreement"]["dof"].get<int>(), 3);
  std::string where;
  EXPECT_TRUE(all_finite(j, &where)) << where;
  // The joint soil as another wheel's prior.
  const CliRun d = wtim("diagnose --config " + kWheelA + " --data " + a + " --folds 2 --quiet --candidates sidewalls " +
                        "--reference " + out);
  EXPECT_EQ(d.exit_code, 0) << d.err;
}

TEST(WtimFit, AJointFitsFlagsAreCheckedBeforeAnyWork) {
  const std::string a = synthetic_csv("joint_flags_a"), b = wheel_b_csv("joint_flags");
  const CliRun unpaired = wtim("fit --config " + kWheelA + " --data " + a + " --data " + b + " --shared 'soil.*'");
  EXPECT_NE(unpaired.exit_code, 0);
  EXPECT_NE(unpaired.err.find("1 --config and 2 --data"), std::string::npos) << unpaired.err;
  const CliRun unshared = wtim("fit --config " + kWheelA + " --data " + a + " --config " + kWheelB + " --data " + b);
  EXPECT_NE(unshared.exit_code, 0);
  EXPECT_NE(unshared.err.find("--shared"), std::string::npos) << unshared.err;
  const CliRun lonely = wtim("fit --config " + kWheelA + " --data " + a + " --shared 'soil.*'");
  EXPECT_NE(lonely.exit_code, 0);
  EXPECT_NE(lonely.err.find("at least two"), std::string::npos) << lonely.err;
  const CliRun unknown = wtim("fit --config " + kWheelA + " --data " + a + " --config " + kWheelB + " --data " + b +
                              " --shared 'wheel.*'");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("'wheel.*' names none of the free parameters"), std::string::npos) << unknown.err;
  // A dataset that cannot be fitted is named, and the run fails.
  const std::string empty = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.joint_empty.csv";
  std::ofstream(empty) << "slip,load_N,drawbar_N\n0.1,60,5\n";
  const CliRun few = wtim("fit --quiet --config " + kWheelA + " --data " + a + " --config " + kWheelB + " --data " +
                          empty + " --shared 'soil.*'");
  EXPECT_NE(few.exit_code, 0);
  EXPECT_NE(few.err.find("dataset 2"), std::string::npos) << few.err;
}

TEST(WtimFit, StartValuesAndFreeListsAreValidated) {
  const std::string data = synthetic_csv("start");
  const CliRun start = wtim("fit --config " + kWheelA + " --data " + data + " --start soil.sinkage_exponent=0");
  EXPECT_NE(start.exit_code, 0) << start.out;
  EXPECT_NE(start.err.find("--start"), std::string::npos) << start.err;
  EXPECT_NE(start.err.find("sinkage_exponent"), std::string::npos) << start.err;
  const CliRun free = wtim("fit --config " + kWheelA + " --data " + data + " --free c,,phi");
  EXPECT_NE(free.exit_code, 0) << free.out;
  EXPECT_NE(free.err.find("empty item"), std::string::npos) << free.err;
}

/// `csv` with one cell of its data row `row` (1 = the first) replaced.
std::string with_cell(const std::string& csv, int row, const std::string& column, const std::string& value) {
  std::istringstream in(csv);
  std::string line, out, header;
  std::getline(in, header);
  out = header + "\n";
  std::size_t col = 0;
  for (std::size_t pos = 0, next; (next = header.find(',', pos)) != std::string::npos && header.substr(pos, next - pos) != column;
       pos = next + 1) {
    ++col;
  }
  for (int i = 1; std::getline(in, line); ++i) {
    if (i == row) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      cells.at(col) = value;
      line.clear();
      for (std::size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
    }
    out += line + "\n";
  }
  return out;
}

// Issue 14, item 4: one row the model cannot evaluate is rejected with its
// line and reason, and the fit goes on with the rest.
TEST(WtimFit, ARowTheModelCannotEvaluateIsRejectedNotTheWholeFit) {
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.beta90.csv";
  std::ofstream(path) << with_cell(::wtim::test::read_text_file(synthetic_csv("beta90_src")), 3, "slip_angle_deg", "90");
  const CliRun r = wtim("fit --config " + kWheelA + " --data " + path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["failed"].get<bool>());
  EXPECT_TRUE(j["solver"]["converged"].get<bool>());
  ASSERT_EQ(j["samples"]["rejected"].size(), 1u) << j["samples"].dump();
  EXPECT_EQ(j["samples"]["rejected"][0]["line"], 4);
  EXPECT_NE(j["samples"]["rejected"][0]["reason"].get<std::string>().find("slip_angle_deg = 90"), std::string::npos);
  EXPECT_NEAR(j["params"]["soil.friction_angle_deg"]["value"].get<double>(), 37.2, 1.5);
}

// Issue 14, items 4 and 5: a solve that Ceres calls converged at its start,
// because one absurd cell (FLT_MAX, a sensor sentinel) dominates the cost's
// relative change, is reported as failed: exit 2, the whole JSON, failed
// true, solver.converged false, nothing identifiable.
TEST(WtimFit, ASolveThatNeverLeftItsStartIsReportedAsFailed) {
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.fltmax.csv";
  std::ofstream(path) << with_cell(::wtim::test::read_text_file(synthetic_csv("fltmax_src")), 3, "drawbar_N", "3.4e38");
  // [limits] would reject the cell at the edge; widened, the solver's own
  // check is what must catch it.
  const std::string config = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.wide_limits.toml";
  std::ofstream(config) << ::wtim::test::read_text_file(kWheelA) << "\n[limits]\ndrawbar_N = 1e39\n";
  const CliRun r = wtim("fit --config " + config + " --data " + path + " --start c=5000,phi=20,K=0.05");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["failed"].get<bool>());
  EXPECT_FALSE(j["solver"]["converged"].get<bool>());
  EXPECT_FALSE(j["identifiable"].get<bool>());
  EXPECT_NE(r.err.find("FAILED"), std::string::npos) << r.err;
}

// Issue 14, item 10: every axis is capped, and so is their product.
TEST(WtimSweep, TheProductOfTheAxesIsCapped) {
  const CliRun r = wtim("sweep --config " + kWheelA + " --load 50,60,70,80,90,100,110,120,130,140 --slip 0:0.99999:0.00001 " +
                        "--slip-angle 0,1,2,3,4,5,6,7,8,9");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
  EXPECT_NE(r.err.find("more than 1000000"), std::string::npos) << r.err;
}

// Issue 14, item 5: a cell beyond any wheel's range is rejected at the edge
// with its line and value, and the fit goes on with the rest.
TEST(WtimFit, ACellBeyondThePhysicalLimitsIsRejectedWithItsLine) {
  const std::string path = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.limits.csv";
  std::ofstream(path) << with_cell(::wtim::test::read_text_file(synthetic_csv("limits_src")), 3, "drawbar_N", "1e10");
  const CliRun r = wtim("fit --config " + kWheelA + " --data " + path + " --start c=5000,phi=20,K=0.05");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["samples"]["rejected"].size(), 1u);
  EXPECT_EQ(j["samples"]["rejected"][0]["line"], 4);
  EXPECT_NE(j["samples"]["rejected"][0]["reason"].get<std::string>().find("'drawbar_N' has 1e+10, beyond [limits]"),
            std::string::npos)
      << j["samples"]["rejected"][0]["reason"];
  EXPECT_NEAR(j["params"]["soil.friction_angle_deg"]["value"].get<double>(), 37.2, 1.5);
  // A stated sigma of 1e-300 (a null sigma in the report) is rejected too.
  std::ofstream(path) << with_cell(::wtim::test::read_text_file(synthetic_csv("limits_src")), 5, "drawbar_std_N", "1e-300");
  const CliRun tiny = wtim("compare --config " + kWheelA + " --data " + path);
  EXPECT_NE(tiny.err.find("'drawbar_std_N' has 1e-300"), std::string::npos) << tiny.err;
}

// Issue 16: a slip error correlated in time needs each row's time; a row
// without it is rejected with its line, and the JSON says what widened sigma.
TEST(WtimFit, AStatedSlipCorrelationNeedsEachRowsTime) {
  const std::string config = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.correlated.toml";
  std::ofstream(config) << ::wtim::test::read_text_file(kWheelA)
                        << "\n[noise]\nslip_std = 0.01\nslip_correlation_time_s = 5.0\n";
  std::istringstream in(::wtim::test::read_text_file(synthetic_csv("correlated_src")));
  std::string line, csv;
  std::getline(in, line);
  csv = line + ",time_s\n";
  for (int row = 1; std::getline(in, line); ++row) csv += line + "," + (row == 3 ? "" : std::to_string(row)) + "\n";
  const std::string data = std::string(WTIM_BINARY_DIR) + "/wtim_cli_test.correlated.csv";
  std::ofstream(data) << csv;
  const CliRun r = wtim("fit --quiet --config " + config + " --data " + data);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["samples"]["rejected"].size(), 1u);
  EXPECT_EQ(j["samples"]["rejected"][0]["line"], 4);
  EXPECT_NE(j["samples"]["rejected"][0]["reason"].get<std::string>().find("time_s is empty"), std::string::npos);
  EXPECT_EQ(j["slip_correlation"]["time_s"].get<double>(), 5.0);
  EXPECT_GT(j["slip_correlation"]["variance_ratio"].get<double>(), 1.0);
}

// Issue 14, items 9 and 12: number flags are finite decimal numbers.
TEST(WtimFlags, NumbersAreFiniteAndDecimal) {
  const CliRun hex = wtim("eval --config " + kWheelA + " --load 0x40 --slip 0.3");
  EXPECT_NE(hex.exit_code, 0) << hex.out;
  EXPECT_NE(hex.err.find("--load"), std::string::npos) << hex.err;
  EXPECT_NE(hex.err.find("0x40"), std::string::npos) << hex.err;
  const CliRun inf = wtim("sweep --config " + kWheelA + " --load 60 --slip 0.1 --as-measurements --drawbar-sigma inf");
  EXPECT_NE(inf.exit_code, 0) << inf.out;
  EXPECT_EQ(inf.out.find("inf"), std::string::npos) << "inf cells written: " << inf.out;
  EXPECT_NE(inf.err.find("--drawbar-sigma"), std::string::npos) << inf.err;
}

TEST(WtimProvenance, VersionAndEveryJsonOutputSayWhereTheyCameFrom) {
  const CliRun v = wtim("--version");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("(commit "), std::string::npos) << v.out;
  const CliRun r = wtim("eval --config " + kWheelA + " --load 64.68 --slip 0.3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json p = nlohmann::json::parse(r.out)["provenance"];
  EXPECT_EQ(p["config"]["path"], kWheelA);
  EXPECT_EQ(p["config"]["sha256"], *sha256_of_file(kWheelA));
  EXPECT_EQ(p["config"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_TRUE(p["data"].is_array() && p["data"].empty());
  EXPECT_TRUE(p["seed"].is_null());
  EXPECT_EQ(v.out.find(p["commit"].get<std::string>()) != std::string::npos, true) << "one commit in both";
}

TEST(WtimBench, PrintsTheTimingKeys) {
  const CliRun r = wtim("bench --iterations 200");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"eval_ns", "solve_ns", "reference_eval_ns", "reference_solve_ns", "speedup"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  }
  EXPECT_NEAR(j["speedup"].get<double>(), j["reference_eval_ns"].get<double>() / j["eval_ns"].get<double>(), 1e-9);
  EXPECT_LT(j["relative_error"].get<double>(), 5e-3);
  EXPECT_NE(wtim("bench --iterations 0").exit_code, 0);
}

}  // namespace
}  // namespace wtim
