// The plant's frames out to a CAN socket and/or a candump -L log.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "wtim/drivers/candump_log.hpp"
#include "wtim/drivers/fd_transport.hpp"
#include "wtim/plant/frame_sink.h"

namespace wtim::plant_tool {

class BusSink : public plant::FrameSink {
 public:
  /// Either may be null: a run without CAN writes the log only.
  BusSink(drivers::FdTransport* transport, std::ostream* log, std::string log_interface)
      : transport_(transport), log_(log), log_interface_(std::move(log_interface)) {
    if (log_ != nullptr) writer_ = std::make_unique<drivers::CandumpWriter>(*log_);
  }

  void send(const drivers::CanFrame& frame) override;

  std::uint64_t written() const { return written_; }
  std::uint64_t write_failures() const { return write_failures_; }  ///< by the transport's reasons in its counters
  std::uint64_t logged() const { return writer_ ? writer_->written() : 0; }

 private:
  drivers::FdTransport* transport_;
  std::ostream* log_;
  std::string log_interface_;
  std::unique_ptr<drivers::CandumpWriter> writer_;
  std::uint64_t written_ = 0;
  std::uint64_t write_failures_ = 0;
};

}  // namespace wtim::plant_tool
