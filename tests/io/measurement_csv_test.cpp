// The measurement CSV: round trip, missing channels, and bad rows reported
// with their line number and counted, never dropped silently.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "wtim/io/measurement_csv.h"
#include "wtim/params.h"

namespace wtim {
namespace {

MeasurementTable parse(const std::string& text) {
  std::istringstream in(text);
  return parse_measurement_csv(in, "m.csv");
}

TEST(MeasurementCsv, RoundTripKeepsValuesAndMissingChannels) {
  std::vector<Measurement> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[i].slip = 0.1 * i - 0.5;
    rows[i].slip_angle_rad = 4.0 * i * kDegToRad;
    rows[i].load_N = 60.0 + i;
    rows[i].channel(Channel::kDrawbar) = 1.5 * i;
    rows[i].channel(Channel::kTorque) = 0.25 + i;
    rows[i].sigma[static_cast<int>(Channel::kTorque)] = 0.01;
  }
  rows[1].channel(Channel::kDrawbar).reset();  // a missing cell
  std::ostringstream out;
  write_measurement_csv(out, rows);
  const MeasurementTable t = parse(out.str());
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_TRUE(t.rejected.empty());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t.rows[i].slip, rows[i].slip, 1e-12);
    EXPECT_NEAR(t.rows[i].slip_angle_rad, rows[i].slip_angle_rad, 1e-12);
    EXPECT_EQ(t.rows[i].channel(Channel::kDrawbar).has_value(), rows[i].channel(Channel::kDrawbar).has_value());
    EXPECT_FALSE(t.rows[i].channel(Channel::kLateral).has_value());  // absent column
    EXPECT_NEAR(*t.rows[i].channel(Channel::kTorque), *rows[i].channel(Channel::kTorque), 1e-12);
    EXPECT_EQ(t.rows[i].line, i + 2);
  }
}

TEST(MeasurementCsv, BadRowsAreRejectedWithLineAndReason) {
  const MeasurementTable t = parse(
      "slip,slip_angle_deg,load_N,drawbar_N,extra\n"
      "0.1,0,60,5,x\n"
      "1.5,0,60,5,x\n"    // slip outside [-1, 1]
      "0.1,0,-3,5,x\n"    // negative load
      "0.1,0,60,nan,x\n"  // NaN
      "0.1,0,60\n"        // short row
      "0.2,0,60,,x\n"     // a missing cell is fine
      "0.1,zero,60,5,x\n");
  EXPECT_EQ(t.rows.size(), 2u);
  ASSERT_EQ(t.rejected.size(), 5u);
  EXPECT_EQ(t.rejected[0].line, 3);
  EXPECT_NE(t.rejected[0].reason.find("'slip'"), std::string::npos) << t.rejected[0].reason;
  EXPECT_NE(t.rejected[1].reason.find("'load_N'"), std::string::npos);
  EXPECT_NE(t.rejected[2].reason.find("'drawbar_N'"), std::string::npos);
  EXPECT_NE(t.rejected[3].reason.find("cells"), std::string::npos);
  EXPECT_NE(t.rejected[4].reason.find("'slip_angle_deg'"), std::string::npos);
  EXPECT_NE(t.rejected[4].reason.find("m.csv:8"), std::string::npos);
  ASSERT_EQ(t.notes.size(), 1u);
  EXPECT_NE(t.notes[0].find("'extra'"), std::string::npos);
}

TEST(MeasurementCsv, HeaderWithoutRequiredColumnsIsAnError) {
  EXPECT_THROW(parse("slip_angle_deg,load_N\n0,60\n"), std::runtime_error);
  EXPECT_THROW(parse(""), std::runtime_error);
}

// Issue 14, item 11: a duplicated column used to be read from its first
// copy without a word, and a byte-order mark hid the first column's name.
TEST(MeasurementCsv, ADuplicatedColumnIsAnErrorNamingIt) {
  try {
    parse("slip,load_N,torque_Nm,torque_Nm\n0.1,60,1,2\n");
    FAIL() << "a duplicated column was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'torque_Nm' twice (columns 3 and 4)"), std::string::npos) << e.what();
  }
}

TEST(MeasurementCsv, AUtf8ByteOrderMarkIsStripped) {
  const MeasurementTable t = parse("\xEF\xBB\xBFslip,load_N,torque_Nm\n0.1,60,1.5\n");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(t.rows[0].slip, 0.1);
  EXPECT_TRUE(t.notes.empty()) << t.notes.front();
}

constexpr double kRadius_m = 0.092;
constexpr double kSlipRoundTripTol = 1e-12;

MeasurementTable parse_with_radius(const std::string& text, std::optional<double> radius_m = kRadius_m) {
  std::istringstream in(text);
  return parse_measurement_csv(in, "m.csv", SlipDerivation{radius_m});
}

/// A row whose speeds are those of a wheel at slip s (eq 20): driving,
/// r omega = V and v = (1 - s) V; skidding, v = V and r omega = (1 + s) V.
std::string speeds_row(double slip, double speed_m_s) {
  const double rim = slip >= 0.0 ? speed_m_s : (1.0 + slip) * speed_m_s;
  const double ground = slip >= 0.0 ? (1.0 - slip) * speed_m_s : speed_m_s;
  std::ostringstream row;
  row.precision(17);
  row << rim / kRadius_m << "," << ground << ",60,1.0\n";
  return row.str();
}

TEST(MeasurementCsv, SlipIsDerivedFromSpeedsWhenTheColumnIsAbsent) {
  std::string text = "omega_rad_s,ground_speed_m_s,load_N,torque_Nm\n";
  std::vector<double> slips;
  for (double s = -0.9; s <= 0.9 + 1e-9; s += 0.15) slips.push_back(s);
  for (double s : slips) text += speeds_row(s, 0.35);
  text += speeds_row(0.4, -0.2);  // reversing: same slip
  slips.push_back(0.4);
  const MeasurementTable t = parse_with_radius(text);
  ASSERT_TRUE(t.rejected.empty()) << t.rejected[0].reason;
  ASSERT_EQ(t.rows.size(), slips.size());
  for (std::size_t i = 0; i < slips.size(); ++i) {
    EXPECT_NEAR(t.rows[i].slip, slips[i], kSlipRoundTripTol) << "row " << i;
    EXPECT_TRUE(t.rows[i].slip_derived);
  }
  ASSERT_EQ(t.notes.size(), 1u);
  EXPECT_NE(t.notes[0].find("derived"), std::string::npos) << t.notes[0];
}

TEST(MeasurementCsv, AnEmptySlipCellIsDerivedAndAMeasuredSlipWins) {
  const MeasurementTable t = parse_with_radius(
      "slip,omega_rad_s,ground_speed_m_s,load_N,torque_Nm\n"
      ",4.0,0.184,60,1\n"     // r omega = 0.368: s = 0.5
      "0.3,4.0,0.184,60,1\n"  // the slip column is the measurement
      ",0,0,60,1\n");         // at rest: slip 0
  ASSERT_TRUE(t.rejected.empty()) << t.rejected[0].reason;
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_NEAR(t.rows[0].slip, 0.5, kSlipRoundTripTol);
  EXPECT_TRUE(t.rows[0].slip_derived);
  EXPECT_EQ(t.rows[1].slip, 0.3);
  EXPECT_FALSE(t.rows[1].slip_derived);
  EXPECT_EQ(t.rows[2].slip, 0.0);
}

TEST(MeasurementCsv, RowsWithoutSlipOrSpeedsAreRejectedNamingTheColumns) {
  const MeasurementTable t = parse_with_radius(
      "slip,omega_rad_s,ground_speed_m_s,load_N,torque_Nm\n"
      ",,0.2,60,1\n"      // no omega
      ",3.0,,60,1\n"      // no ground speed
      ",-3.0,0.2,60,1\n"  // wheel backwards, ground forwards: slip outside [-1, 1]
      ",3.0,0.2,60,1\n");
  ASSERT_EQ(t.rows.size(), 1u);
  ASSERT_EQ(t.rejected.size(), 3u);
  EXPECT_EQ(t.rejected[0].line, 2);
  EXPECT_NE(t.rejected[0].reason.find("'omega_rad_s' (empty)"), std::string::npos) << t.rejected[0].reason;
  EXPECT_NE(t.rejected[0].reason.find("m.csv:2"), std::string::npos) << t.rejected[0].reason;
  EXPECT_NE(t.rejected[1].reason.find("'ground_speed_m_s' (empty)"), std::string::npos) << t.rejected[1].reason;
  EXPECT_NE(t.rejected[2].reason.find("outside [-1, 1]"), std::string::npos) << t.rejected[2].reason;
  EXPECT_NE(t.rejected[2].reason.find("-3"), std::string::npos) << t.rejected[2].reason;
}

// Issue 14, item 12: a wheel at rest used to become slip 0 without a word.
TEST(MeasurementCsv, AWheelAtRestIsNamedInTheNotes) {
  const MeasurementTable t =
      parse_with_radius("omega_rad_s,ground_speed_m_s,load_N,torque_Nm\n0,0,60,1.0\n4.0,0.184,60,1\n0,0,60,1.0\n");
  ASSERT_EQ(t.rows.size(), 3u);
  bool named = false;
  for (const std::string& n : t.notes) named = named || n.find("2 rows of a wheel at rest") != std::string::npos;
  EXPECT_TRUE(named) << (t.notes.empty() ? "no notes" : t.notes.back());
  EXPECT_NE(t.notes.back().find("lines 2, 4"), std::string::npos) << t.notes.back();
}

TEST(MeasurementCsv, WithoutARadiusSlipCannotBeDerived) {
  // Empty slip cells with no radius: the row is rejected and says so.
  const MeasurementTable t = parse_with_radius("slip,omega_rad_s,ground_speed_m_s,load_N\n,3,0.2,60\n", std::nullopt);
  ASSERT_EQ(t.rejected.size(), 1u);
  EXPECT_NE(t.rejected[0].reason.find("wheel radius (not given)"), std::string::npos) << t.rejected[0].reason;
  // No slip column at all: the whole file, naming what is missing.
  try {
    parse_with_radius("omega_rad_s,ground_speed_m_s,load_N\n3,0.2,60\n", std::nullopt);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no wheel radius"), std::string::npos) << e.what();
  }
  try {
    parse_with_radius("omega_rad_s,load_N\n3,60\n");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'ground_speed_m_s'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_with_radius("slip,load_N\n0.1,60\n", -0.1), std::runtime_error);
}

TEST(MeasurementCsv, QuotedCellsAndCrlfAreRead) {
  const MeasurementTable t = parse("\"slip\",load_N,torque_Nm\r\n\"0.3\",60,\"1.25\"\r\n");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(*t.rows[0].channel(Channel::kTorque), 1.25);
}

TEST(MeasurementCsv, ReadsTheRealCmuData) {
  const std::string path = std::string(WTIM_SHARED_DATA_DIR) + "/cmu-k10mini-smooth/measurements.csv";
  if (!std::ifstream(path)) {
    if (std::getenv("WTIM_REQUIRE_SHARED_DATA") != nullptr) FAIL() << path << " is required";
    GTEST_SKIP() << "../shared/data is absent (a user's clone): " << path;
  }
  const MeasurementTable t = read_measurement_csv(path);
  EXPECT_EQ(t.rows.size() + t.rejected.size(), 189u);  // 190 lines with the header
  EXPECT_TRUE(t.rejected.empty());
  for (const Measurement& m : t.rows) {
    EXPECT_TRUE(m.channel(Channel::kDrawbar).has_value());
    EXPECT_TRUE(m.sigma[static_cast<int>(Channel::kDrawbar)].has_value());
  }
  // trial, carriage and rim speeds are not used: each gets a note.  The
  // load's noise is (issue 16): every row states it.
  EXPECT_EQ(t.notes.size(), 3u);
  for (const Measurement& m : t.rows) EXPECT_GT(m.input_std.load_N.value_or(0.0), 0.0) << "line " << m.line;
}

}  // namespace
}  // namespace wtim
