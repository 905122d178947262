#include "wtim/node/lcm_bus.h"

#include <arpa/inet.h>

#include <climits>
#include <cstdint>


namespace wtim::node {

/// lcm-cpp's handler: every input channel goes through dispatch_input, the
/// same function the replay of an LCM log uses.
/// liblcm's C subscription rather than lcm-cpp's member-function template,
/// whose callback trips UBSan's vptr check (lcm-cpp-impl.hpp, seen in a
/// memq test under ./dev.sh sanitize).
struct LcmBus::InputHandlers {
  EstimationLoop* loop;
  const ChannelNames* names;
  static void on_message(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
    const auto* self = static_cast<const InputHandlers*>(user);
    dispatch_input(*self->names, channel, rbuf->data, rbuf->data_size, self->loop);
  }
};

namespace {

template <typename Message, typename Handler>
DispatchResult decode_and(const void* data, std::size_t size, Handler&& handle) {
  Message m{};
  if (size > static_cast<std::size_t>(INT32_MAX) || m.decode(data, 0, static_cast<int>(size)) < 0) {
    return DispatchResult::kUndecodable;
  }
  handle(m);
  return DispatchResult::kHandled;
}

DispatchResult dispatch_decoded(const ChannelNames& names, const std::string& channel, const void* data,
                                std::size_t size, EstimationLoop* loop) {
  RobotInputs& in = loop->inputs();
  if (channel == names.of(LcmChannel::kGroundSpeed)) {
    return decode_and<ground_speed_t>(data, size, [&](const ground_speed_t& m) { in.on_ground_speed(m); });
  }
  if (channel == names.of(LcmChannel::kWheelLoad)) {
    return decode_and<wheel_load_t>(data, size, [&](const wheel_load_t& m) { in.on_wheel_load(m); });
  }
  if (channel == names.of(LcmChannel::kAttitude)) {
    return decode_and<attitude_t>(data, size, [&](const attitude_t& m) { in.on_attitude(m); });
  }
  if (channel == names.of(LcmChannel::kBodyRate)) {
    return decode_and<body_rate_t>(data, size, [&](const body_rate_t& m) { in.on_body_rate(m); });
  }
  if (channel == names.of(LcmChannel::kDrawbar)) {
    return decode_and<drawbar_t>(data, size, [&](const drawbar_t& m) { in.on_drawbar(m); });
  }
  if (channel == names.of(LcmChannel::kSinkage)) {
    return decode_and<sinkage_t>(data, size, [&](const sinkage_t& m) { in.on_sinkage(m); });
  }
  if (channel == names.of(LcmChannel::kCommand)) {
    return decode_and<command_t>(data, size, [&](const command_t& m) { loop->on_command(m); });
  }
  return DispatchResult::kNotAnInput;
}

/// The host of a udpm://HOST:PORT?... URL is an IPv4 multicast address: only
/// then is a missing multicast route the likely reason LCM could not open it.
bool is_multicast_address(const std::string& url) {
  const std::string rest = url.substr(std::string("udpm://").size());
  const std::string host = rest.substr(0, rest.find_first_of(":?"));
  in_addr a{};
  if (::inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 28) == 0xE;  // 224.0.0.0/4
}

}  // namespace

DispatchResult dispatch_input(const ChannelNames& names, const std::string& channel, const void* data,
                              std::size_t size, EstimationLoop* loop) {
  const DispatchResult r = dispatch_decoded(names, channel, data, size, loop);
  if (r == DispatchResult::kUndecodable) loop->refuse_input();
  return r;
}

LcmBus::LcmBus() = default;
LcmBus::~LcmBus() = default;

bool LcmBus::open(const std::string& url, const ChannelNames& names, std::string* error) {
  names_ = names;
  const std::string u = url.empty() ? kDefaultLcmUrl : url;
  lcm_ = std::make_unique<lcm::LCM>(u);
  if (lcm_->good()) return true;
  *error = "cannot open LCM URL '" + u + "' (--lcm-url, or the config's key 'node.lcm_url'; LCM's own reason is printed above).";
  if (u.rfind("udpm://", 0) == 0 && !is_multicast_address(u)) {
    *error += " A udpm URL needs an IPv4 multicast address (224.0.0.0 to 239.255.255.255) and a port, e.g. "
              "udpm://239.255.76.67:7667?ttl=0.";
  } else if (u.rfind("udpm://", 0) == 0) {
    *error +=
        " udpm needs a multicast route: on one host, `sudo ip route add 224.0.0.0/4 dev lo` "
        "(or in a private network namespace: `unshare -rn sh -c 'ip link set lo up && ip route add "
        "224.0.0.0/4 dev lo && wtim-node ...'`); or pass another provider with --lcm-url, "
        "e.g. --lcm-url memq:// for a single process.";
  }
  return false;
}

bool LcmFeedForwardSink::open(const std::string& url, const ChannelNames& names, FeedForwardInputs* inputs,
                              std::size_t num_wheels, std::string* error, LcmBus* main_bus) {
  channel_ = names.of(LcmChannel::kTractionFf);
  encoded_.resize(static_cast<std::size_t>(traction_ff_t{}.getEncodedSize()));
  inputs_ = inputs;
  num_wheels_ = num_wheels;
  const std::string u = url.empty() ? kDefaultLcmUrl : url;
  if (main_bus != nullptr && u.rfind("file://", 0) == 0) {
    shared_ = main_bus;  // one writer of the log file; no commands come from it
    return true;
  }
  lcm_ = std::make_unique<lcm::LCM>(u);
  if (!lcm_->good()) {
    *error = "cannot open LCM URL '" + u + "' for the fast path's WTIM_TRACTION_FF";
    return false;
  }
  lcm_subscribe(lcm_->getUnderlyingLCM(), names.of(LcmChannel::kCommand).c_str(), &LcmFeedForwardSink::on_command, this);
  return true;
}

void LcmFeedForwardSink::on_command(const lcm_recv_buf_t* rbuf, const char* /*channel*/, void* self) {
  auto* sink = static_cast<LcmFeedForwardSink*>(self);
  command_t c{};
  if (c.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;  // the estimation thread counts it
  if (c.command == command_t::COMMAND_SET_TARGET_SLIP) apply_target_slip(c, sink->num_wheels_, sink->inputs_);
}

bool LcmFeedForwardSink::publish(const traction_ff_t& m) {
  const int size = m.encode(encoded_.data(), 0, static_cast<int>(encoded_.size()));
  if (size < 0) return false;
  const auto n = static_cast<unsigned>(size);
  if (shared_ != nullptr ? !shared_->publish_encoded(channel_, encoded_.data(), n)
                         : lcm_->publish(channel_, encoded_.data(), n) != 0) {
    return false;
  }
  published_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool LcmBus::publish_encoded(const std::string& channel, const void* data, unsigned size) {
  const std::lock_guard<std::mutex> lock(publish_mutex_);
  return lcm_->publish(channel, data, size) == 0;
}

void LcmBus::subscribe_inputs(EstimationLoop* loop) {
  handlers_ = std::make_unique<InputHandlers>(InputHandlers{loop, &names_});
  for (const LcmChannelInfo& c : kLcmChannelInfo) {
    if (c.input) lcm_subscribe(lcm_->getUnderlyingLCM(), names_.of(c.id).c_str(), &InputHandlers::on_message, handlers_.get());
  }
}

bool LcmBus::handle(int timeout_ms) {
  // Then whatever else is queued: one message per call left the robot inputs
  // a solve behind the CAN samples, which then found no ground speed within
  // the alignment tolerance (HIL scenario 4: half the samples misaligned).
  // Bounded, so that a flood of input messages cannot hold the loop.
  constexpr int kMaxMessagesPerCall = 1000;
  int handled = lcm_->handleTimeout(timeout_ms);
  for (int i = 1; handled > 0 && i < kMaxMessagesPerCall; ++i) handled = lcm_->handleTimeout(0);
  return handled >= 0;
}

}  // namespace wtim::node
