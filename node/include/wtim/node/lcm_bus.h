// The node's LCM side: publishes the four output channels and feeds the
// input channels into an EstimationLoop.  handle() runs in the estimation
// thread, so inputs and estimation share one thread and need no locks.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "wtim/node/channel_names.h"
#include "wtim/node/estimation_loop.h"
#include "wtim/node/fast_path.h"

namespace wtim::node {

/// LCM's default URL, written out so that messages can name it.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

enum class DispatchResult { kHandled, kNotAnInput, kUndecodable };

/// Decodes one message of an input channel (`names`' ground speed, ...,
/// command) into `loop`.  The live subscriptions and the replay of an LCM
/// log both come through here.
DispatchResult dispatch_input(const ChannelNames& names, const std::string& channel, const void* data,
                              std::size_t size, EstimationLoop* loop);

class LcmBus : public MessageSink {
 public:
  LcmBus();
  ~LcmBus() override;
  /// Opens `url` (empty: LCM's default), to publish and subscribe on
  /// `names`.  False with a message that says why and how to fix it (e.g.
  /// no multicast route).
  bool open(const std::string& url, const ChannelNames& names, std::string* error);
  /// Routes the input channels to `loop`.
  void subscribe_inputs(EstimationLoop* loop);
  /// Dispatches every pending input message (waiting at most `timeout_ms`
  /// for the first, and at most 1000 per call).
  /// Returns false on an LCM error.
  bool handle(int timeout_ms);

  void publish(const wheel_state_t& m) override { send(names_.of(LcmChannel::kWheelState), m); }
  void publish(const soil_estimate_t& m) override { send(names_.of(LcmChannel::kSoilEstimate), m); }
  void publish(const traction_ff_t& m) override { send(names_.of(LcmChannel::kTractionFf), m); }
  void publish(const health_t& m) override { send(names_.of(LcmChannel::kHealth), m); }

  std::uint64_t published() const { return published_; }
  std::uint64_t publish_failures() const { return publish_failures_; }
  /// Raw access for tests, on the main thread (publications through it are
  /// not serialised with the fast path's).
  lcm::LCM& lcm() { return *lcm_; }
  /// An encoded message from another thread (the fast path's, when both
  /// write one log file), serialised with this bus's own publications.
  bool publish_encoded(const std::string& channel, const void* data, unsigned size);

 private:
  template <typename Message>
  void send(const std::string& channel, const Message& m) {
    const std::lock_guard<std::mutex> lock(publish_mutex_);
    if (lcm_->publish(channel, &m) == 0) {
      ++published_;
    } else {
      ++publish_failures_;
    }
  }

  struct InputHandlers;
  std::unique_ptr<lcm::LCM> lcm_;
  ChannelNames names_;
  std::unique_ptr<InputHandlers> handlers_;  ///< lcm-cpp keeps it by pointer
  std::mutex publish_mutex_;  ///< uncontended unless the fast path shares this instance
  std::uint64_t published_ = 0;
  std::uint64_t publish_failures_ = 0;
};

/// The fast path's WTIM_TRACTION_FF, on an LCM instance of its own: the
/// fast-path thread publishes while the estimation thread uses LcmBus, and
/// one instance is not shared across threads.  (With memq:// the two
/// instances are two queues: its messages reach no subscriber of the other.)
/// With file:// it publishes through the node's LcmBus instead: two
/// instances would each open the log file for writing, the second truncating
/// the first's, and their events overwrote each other (found reading such a
/// log back: a corrupt region).
class LcmFeedForwardSink : public FeedForwardSink {
 public:
  /// Also subscribes to the command channel: COMMAND_SET_TARGET_SLIP goes
  /// into `inputs` on the fast path's thread.
  /// `main_bus`: the node's bus, which a file:// URL shares.
  bool open(const std::string& url, const ChannelNames& names, FeedForwardInputs* inputs, std::size_t num_wheels,
            std::string* error, LcmBus* main_bus = nullptr);
  bool publish(const traction_ff_t& m) override;
  int command_fd() const override { return lcm_ ? lcm_->getFileno() : -1; }
  void handle_commands() override {
    if (lcm_) lcm_->handleTimeout(0);
  }
  std::uint64_t published() const { return published_.load(std::memory_order_relaxed); }

 private:
  static void on_command(const lcm_recv_buf_t* rbuf, const char* channel, void* self);

  std::unique_ptr<lcm::LCM> lcm_;  ///< null when publishing through `shared_`
  LcmBus* shared_ = nullptr;
  std::string channel_;
  /// traction_ff_t is of fixed size: encoded here, on the fast path, where
  /// lcm-cpp's publish(channel, msg) would `new` a buffer per message.
  std::vector<std::uint8_t> encoded_;
  FeedForwardInputs* inputs_ = nullptr;
  std::size_t num_wheels_ = 0;
  std::atomic<std::uint64_t> published_{0};  ///< read by the main thread at the end
};

}  // namespace wtim::node
