#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "wtim/io/provenance.h"
#include "wtim/io/wheel_record.h"

namespace wtim {
namespace {

TEST(WheelRecord, JsonHasEveryFieldAndNullsOnFailure) {
  WheelOutput<double> o;
  o.wrench.force_N = {1, 2, 3};
  o.wrench.moment_Nm = {4, -5, 6};
  const nlohmann::json ok = wheel_record_json(o, Status::Ok());
  for (const char* f : kWheelRecordFields) EXPECT_TRUE(ok.contains(f)) << f;
  EXPECT_EQ(ok["torque_Nm"], 5.0);
  EXPECT_EQ(ok["status"], "ok");
  const Status bad = make_status(StatusCode::kSinkageBeyondRadius, "sinkage_m", 0.1, "too deep");
  const nlohmann::json j = wheel_record_json(o, bad);
  EXPECT_TRUE(j["Fx_N"].is_null());
  EXPECT_EQ(j["status"], "sinkage_beyond_radius");
  EXPECT_EQ(j["field"], "sinkage_m");
  EXPECT_NE(j["message"].get<std::string>().find("sinkage_m = 0.1"), std::string::npos);
}

TEST(WheelRecord, CsvRowMatchesTheHeaderAndEscapesMessages) {
  const auto cells = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  const Status bad = make_status(StatusCode::kInvalidInput, "slip", 2, "must be in [-1, 1]");
  EXPECT_EQ(cells(wheel_record_csv_header()), cells(wheel_record_csv_row({}, Status::Ok())));
  EXPECT_EQ(cells(wheel_record_csv_header(SlipField::kOmit)), cells(wheel_record_csv_row({}, Status::Ok(), SlipField::kOmit)));
  EXPECT_EQ(cells(wheel_record_csv_header(SlipField::kOmit)) + 1, cells(wheel_record_csv_header()));
  EXPECT_EQ(wheel_record_csv_header(SlipField::kOmit).find("slip"), std::string::npos);
  const std::string row = wheel_record_csv_row({}, bad);
  EXPECT_NE(row.find("\"slip = 2: must be in [-1, 1]\""), std::string::npos) << row;
  EXPECT_EQ(csv_escape("plain"), "plain");
  EXPECT_EQ(csv_escape("a,\"b"), "\"a,\"\"b\"");
}

}  // namespace
}  // namespace wtim

#include "wtim/io/parse_number.h"

namespace wtim {
namespace {

TEST(ParseNumber, AcceptsOnlyWholeFiniteNumbers) {
  EXPECT_EQ(parse_finite_number("1.5"), 1.5);
  EXPECT_EQ(parse_finite_number("-2e3"), -2000.0);
  EXPECT_EQ(parse_finite_number("+0.25"), 0.25);
  // An underflow is a finite number, not an error (issue 14, item 12).
  ASSERT_TRUE(parse_finite_number("1e-320").has_value());
  EXPECT_GT(*parse_finite_number("1e-320"), 0.0);
  EXPECT_LT(*parse_finite_number("1e-320"), 1e-300);
  // Hexadecimal is not a measurement: std::stod read "0x40" as 64.
  for (const char* bad : {"", "1.5x", "x", "nan", "inf", "-inf", "1e999", " ", "0x40", "0X1p3", "++1", "+-1", " 1"}) {
    EXPECT_FALSE(parse_finite_number(bad).has_value()) << "'" << bad << "'";
  }
}

// FIPS 180-2, appendix B.1: SHA-256("abc"); and a file that is not there.
TEST(Provenance, Sha256OfAFileIsTheStandardDigest) {
  const std::string path = ::testing::TempDir() + "/wtim_sha256_abc.txt";
  {
    std::ofstream out(path, std::ios::binary);
    out << "abc";
  }
  EXPECT_EQ(sha256_of_file(path).value_or(""), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_FALSE(sha256_of_file(path + ".missing").has_value());
  const nlohmann::json p = provenance_json({"", {path, path + ".missing"}, 7ULL});
  EXPECT_TRUE(p["config"].is_null());
  EXPECT_EQ(p["data"][0]["sha256"], *sha256_of_file(path));
  EXPECT_TRUE(p["data"][1]["sha256"].is_null()) << "a file not read again has no digest, not a made-up one";
  EXPECT_EQ(p["seed"], 7);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace wtim
