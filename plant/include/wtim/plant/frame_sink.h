// Where the plant's frames go: a CAN socket, a socketpair, the fault
// injector, or a test's recorder.
#pragma once

#include "wtim/drivers/can_frame.hpp"

namespace wtim::plant {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// `frame.timestamp_ns` is its send time.  Must not block.
  virtual void send(const drivers::CanFrame& frame) = 0;
};

}  // namespace wtim::plant
