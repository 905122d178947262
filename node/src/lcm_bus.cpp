#include "wtim/node/lcm_bus.h"

#include "wtim/node/channels.h"

namespace wtim::node {

/// lcm-cpp's handler methods, one per input type, forwarding to the loop.
struct LcmBus::InputHandlers {
  EstimationLoop* loop;
  void ground_speed(const lcm::ReceiveBuffer*, const std::string&, const ground_speed_t* m) {
    loop->inputs().on_ground_speed(*m);
  }
  void wheel_load(const lcm::ReceiveBuffer*, const std::string&, const wheel_load_t* m) {
    loop->inputs().on_wheel_load(*m);
  }
  void attitude(const lcm::ReceiveBuffer*, const std::string&, const attitude_t* m) { loop->inputs().on_attitude(*m); }
  void drawbar(const lcm::ReceiveBuffer*, const std::string&, const drawbar_t* m) { loop->inputs().on_drawbar(*m); }
  void sinkage(const lcm::ReceiveBuffer*, const std::string&, const sinkage_t* m) { loop->inputs().on_sinkage(*m); }
  void command(const lcm::ReceiveBuffer*, const std::string&, const command_t* m) { loop->on_command(*m); }
};

LcmBus::LcmBus() = default;
LcmBus::~LcmBus() = default;

bool LcmBus::open(const std::string& url, std::string* error) {
  const std::string u = url.empty() ? kDefaultLcmUrl : url;
  lcm_ = std::make_unique<lcm::LCM>(u);
  if (lcm_->good()) return true;
  *error = "cannot open LCM URL '" + u + "' (LCM's own reason is printed above).";
  if (u.rfind("udpm://", 0) == 0) {
    *error +=
        " udpm needs a multicast route: on one host, `sudo ip route add 224.0.0.0/4 dev lo` "
        "(or in a private network namespace: `unshare -rn sh -c 'ip link set lo up && ip route add "
        "224.0.0.0/4 dev lo && wtim-node ...'`); or pass another provider with --lcm-url, "
        "e.g. --lcm-url memq:// for a single process.";
  }
  return false;
}

void LcmBus::subscribe_inputs(EstimationLoop* loop) {
  handlers_ = std::make_unique<InputHandlers>(InputHandlers{loop});
  InputHandlers* h = handlers_.get();
  lcm_->subscribe(channel::kGroundSpeed, &InputHandlers::ground_speed, h);
  lcm_->subscribe(channel::kWheelLoad, &InputHandlers::wheel_load, h);
  lcm_->subscribe(channel::kAttitude, &InputHandlers::attitude, h);
  lcm_->subscribe(channel::kDrawbar, &InputHandlers::drawbar, h);
  lcm_->subscribe(channel::kSinkage, &InputHandlers::sinkage, h);
  lcm_->subscribe(channel::kCommand, &InputHandlers::command, h);
}

bool LcmBus::handle(int timeout_ms) { return lcm_->handleTimeout(timeout_ms) >= 0; }

}  // namespace wtim::node
