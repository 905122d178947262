// The node's CAN-reading thread.  It polls the CAN fd, runs every frame
// through the CanFrontEnd and pushes completed wheel measurements into a
// bounded lock-free queue; it never waits on estimation or publishing.  A
// full queue drops the measurement and counts it.  Frames to send (RTR
// requests, velocity commands) come the other way through a second queue.
// Steady state is allocation-free: fixed-capacity queues, poll(2), and a
// mutex held only to copy the counters.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include <boost/lockfree/spsc_queue.hpp>

#include "wtim/drivers/fd_transport.hpp"
#include "wtim/node/can_front_end.h"
#include "wtim/node/node_config.h"

namespace wtim::node {

struct ReaderCounters {
  drivers::TransportCounters transport{};
  std::uint64_t queue_overflows = 0;
  std::uint64_t send_failures = 0;  ///< frames to send the transport refused
  bool end_of_stream = false;       ///< the peer closed (in-process plant ended)
};

class CanReader {
 public:
  /// The reader thread's name (at most 15 characters, pthread_setname_np).
  static constexpr const char* kThreadName = "wtim-can-rx";
  static constexpr std::size_t kQueueCapacity = 1024;  ///< ~2.5 s of 4 wheels at 100 Hz
  static constexpr std::size_t kSendCapacity = 64;
  using MeasurementQueue =
      boost::lockfree::spsc_queue<drivers::WheelMeasurement, boost::lockfree::capacity<kQueueCapacity>>;
  using SendQueue = boost::lockfree::spsc_queue<drivers::CanFrame, boost::lockfree::capacity<kSendCapacity>>;

  CanReader(const NodeConfig& config, drivers::FdTransport* transport);
  ~CanReader();
  CanReader(const CanReader&) = delete;
  CanReader& operator=(const CanReader&) = delete;

  /// Starts the thread; false (with errno in `sys_errno`) if it cannot.
  bool start();
  /// Stops and joins the thread.
  void stop();
  /// Every completed measurement also goes to the fast path (before start()).
  void set_fast_path(class FastPathThread* fast) { fast_ = fast; }
  std::thread::native_handle_type handle() { return thread_.native_handle(); }
  /// Consumer side (one thread only).
  bool pop(drivers::WheelMeasurement& out) { return measurements_.pop(out); }
  /// Queues a frame for the reader thread to send; false if the queue is full.
  bool send(const drivers::CanFrame& frame);
  CanStats stats() const;
  ReaderCounters counters() const;

 private:
  void run();
  void read_pending();
  void send_pending();
  void request_iq(std::int64_t now_ns);
  void publish_stats();

  const NodeConfig& config_;
  drivers::FdTransport* transport_;
  CanFrontEnd front_end_;
  MeasurementQueue measurements_;
  SendQueue outgoing_;
  int wake_fd_ = -1;  ///< eventfd: stop() and send() wake the poll
  std::atomic<bool> running_{false};
  std::thread thread_;
  mutable std::mutex stats_mutex_;
  CanStats stats_copy_;
  ReaderCounters counters_copy_;
  std::uint64_t overflows_ = 0;
  std::uint64_t send_failures_ = 0;
  bool end_of_stream_ = false;
  std::int64_t next_iq_request_ns_ = 0;
  class FastPathThread* fast_ = nullptr;
};

/// CLOCK_REALTIME [ns], the clock of kernel receive timestamps.
std::int64_t realtime_ns();

}  // namespace wtim::node
