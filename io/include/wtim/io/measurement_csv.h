// The measurement CSV shared by every tool: one sample per row, a header row
// naming the columns, a missing channel as an absent column or an empty cell.
//
//   slip, slip_angle_deg, load_N, drawbar_N, lateral_N, torque_Nm, sinkage_m, omega_rad_s
//   optional: time_s, wheel, group, ground_speed_m_s, drawbar_std_N, lateral_std_N,
//             torque_std_Nm, sinkage_std_m,
//             and the inputs' noise: slip_std, omega_std_rad_s,
//             ground_speed_std_m_s, load_std_N, slip_angle_std_deg
//
// A row without slip (absent column or empty cell) gets it from omega_rad_s,
// ground_speed_m_s and the wheel radius of SlipDerivation (row_slip.h).
//
// Malformed rows are reported with their line number and counted, never
// silently dropped; unknown columns are ignored with a note.
#pragma once

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "wtim/channels.h"
#include "wtim/io/row_slip.h"

namespace wtim {

/// The channels' column names, by Channel, from the channel table (channels.h).
inline constexpr std::array<const char*, kNumChannels> kChannelColumns = {
    kChannelInfo[0].column, kChannelInfo[1].column, kChannelInfo[2].column, kChannelInfo[3].column};
inline constexpr std::array<const char*, kNumChannels> kChannelStdColumns = {
    kChannelInfo[0].std_column, kChannelInfo[1].std_column, kChannelInfo[2].std_column, kChannelInfo[3].std_column};
static_assert(kNumChannels == 4, "a new channel needs its column here");

/// The noise std of a row's inputs, where the row states it (each > 0).
/// Slip's comes from slip_std, or from the speeds' through eq 20
/// (estimator/input_noise.h).
struct InputStd {
  std::optional<double> slip;
  std::optional<double> omega_rad_s;
  std::optional<double> ground_speed_m_s;
  std::optional<double> load_N;
  std::optional<double> slip_angle_rad;  ///< the CSV has slip_angle_std_deg
};

/// The columns of InputStd, as they are spelled in the CSV and in [noise].
inline constexpr const char* kSlipStdColumn = "slip_std";
inline constexpr const char* kOmegaStdColumn = "omega_std_rad_s";
inline constexpr const char* kGroundSpeedStdColumn = "ground_speed_std_m_s";
inline constexpr const char* kLoadStdColumn = "load_std_N";
inline constexpr const char* kSlipAngleStdColumn = "slip_angle_std_deg";

struct Measurement {
  int line = 0;  ///< line in the source file (1 = header)
  std::optional<double> time_s;
  int wheel = 0;
  /// The row's design-point label for the lab's grouped cross-validation
  /// (the `group` column, any text); absent: grouped by slip and slip angle.
  std::optional<std::string> group;
  double slip = 0.0;            ///< eq 20, in [-1, 1]
  bool slip_derived = false;    ///< slip came from omega_rad_s and ground_speed_m_s, not the slip column
  double slip_angle_rad = 0.0;  ///< beta (the CSV has slip_angle_deg)
  double load_N = 0.0;          ///< W
  std::optional<double> omega_rad_s;
  std::optional<double> ground_speed_m_s;
  std::array<std::optional<double>, kNumChannels> value;  ///< by Channel
  std::array<std::optional<double>, kNumChannels> sigma;  ///< per-sample noise std, by Channel
  InputStd input_std;                                     ///< per-sample noise std of the inputs

  std::optional<double>& channel(Channel c) { return value[static_cast<int>(c)]; }
  const std::optional<double>& channel(Channel c) const { return value[static_cast<int>(c)]; }
};

struct RejectedRow {
  int line;
  std::string reason;  ///< names the column and the value
};

struct MeasurementTable {
  std::vector<Measurement> rows;
  std::vector<RejectedRow> rejected;
  std::vector<std::string> notes;  ///< e.g. ignored columns
};

/// Reads a measurement CSV.  Throws std::runtime_error only for a file that
/// cannot be read or a header without the required columns; bad rows go to
/// `rejected`.  `slip` says how to derive slip from speeds (the wheel radius).
MeasurementTable read_measurement_csv(const std::string& path, const SlipDerivation& slip = {});
MeasurementTable parse_measurement_csv(std::istream& in, const std::string& source_name,
                                       const SlipDerivation& slip = {});

/// Writes rows with the standard header.  Channels absent in every row are
/// left out; a sigma column is written when any row has that sigma.
void write_measurement_csv(std::ostream& out, const std::vector<Measurement>& rows);

}  // namespace wtim
