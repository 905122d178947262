// What a HIL test needs to know about where it runs: is there a vcan0, must
// there be one, and where do its artefacts go.
//
// hil/run_on_vcan.sh runs the HIL tests on a native vcan0 or inside the QEMU
// guest of hil/vcan_guest.sh.  There a missing vcan0 is a failure; a HIL
// binary started by hand on a machine without CAN skips instead, unless
// WTIM_REQUIRE_VCAN=1 (CI) makes it a failure too.
#pragma once

#include <filesystem>
#include <string>

namespace wtim::hil {

/// True if the named interface exists and is a CAN device (ARPHRD_CAN).
bool can_interface_present(const std::string& name);

/// True if WTIM_REQUIRE_VCAN=1, or inside the HIL guest (WTIM_HIL_GUEST=1),
/// whose /init has brought vcan0 up.
bool vcan_mandatory();

/// The folder for this run's artefacts: $WTIM_HIL_ARTEFACT_DIR (the guest's
/// results share, kept on the host), else a new folder under /tmp.  Created.
std::filesystem::path artefact_dir();

/// Receivers (CAN_RAW, BCM, ...) registered on `interface_name`, from
/// /proc/net/can/rcvlist_*: a tool that has bound its socket shows up here,
/// so a test can wait for it instead of sleeping.  -1 if unreadable.
int can_receivers(const std::string& interface_name);

}  // namespace wtim::hil

/// Skips the current test without vcan0, or fails it where vcan0 is mandatory.
#define WTIM_HIL_REQUIRE_VCAN0()                                                                            \
  do {                                                                                                      \
    if (!::wtim::hil::can_interface_present("vcan0")) {                                                     \
      if (::wtim::hil::vcan_mandatory()) FAIL() << "vcan0 is mandatory here (WTIM_REQUIRE_VCAN=1 or the HIL guest) but missing"; \
      GTEST_SKIP() << "no vcan0: run through hil/run_on_vcan.sh (WTIM_REQUIRE_VCAN=1 to fail)";           \
    }                                                                                                       \
  } while (0)
