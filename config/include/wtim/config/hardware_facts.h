// What a config may state about the hardware ([hardware]), one table: each
// fact, when true, rules out one candidate effect of the lab, which then is
// not tried (a note says so).  The lab must find the effect without such a
// statement; the statement saves a user the fits of what cannot be, and
// keeps a proxy (lugs standing in for something else) out of the verdict.
#pragma once

#include <array>
#include <vector>

#include "wtim/config/config_reader.h"

namespace wtim {

struct HardwareFact {
  const char* key;          ///< [hardware] <key> = true
  const char* meaning;      ///< what it says of the hardware
  const char* contradicts;  ///< the lab effect it rules out (lab/catalogue.h)
};

inline constexpr std::array<HardwareFact, 2> kHardwareFacts = {{
    {"smooth_wheel", "the wheel has no lugs", "grousers"},
    {"torque_at_wheel", "the torque is measured at the wheel hub, after the drivetrain", "drivetrain_friction"},
}};

/// The facts set to true in [hardware]; marks every key of the table as
/// used, and throws ConfigError for a value that is not a boolean.
std::vector<const HardwareFact*> read_hardware_facts(const ConfigReader& reader);

}  // namespace wtim
