#include "bus_sink.h"

namespace wtim::plant_tool {

void BusSink::send(const drivers::CanFrame& frame) {
  if (writer_) writer_->write(frame, log_interface_);
  if (transport_ == nullptr) return;
  if (transport_->write(frame).status == drivers::WriteStatus::kOk) {
    ++written_;
  } else {
    ++write_failures_;
  }
}

}  // namespace wtim::plant_tool
