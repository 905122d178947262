#include "wtim/sim/sim_can_source.h"

#include <chrono>
#include <cstring>
#include <ostream>

#include "wtim/node/can_reader.h"
#include "wtim/sim/plant_messages.h"

namespace wtim::sim {

using node::realtime_ns;

namespace {

/// The plant's step: 1 kHz, so frames leave within 1 ms of their due time.
constexpr auto kStep = std::chrono::milliseconds(1);

class TransportSink : public plant::FrameSink {
 public:
  explicit TransportSink(drivers::FdTransport* t) : transport_(t) {}
  void send(const drivers::CanFrame& frame) override { (void)transport_->write(frame); }

 private:
  drivers::FdTransport* transport_;
};

}  // namespace

bool SimCanSource::init(const SimSettings& sim, std::string* error) {
  try {
    plant_config_ = plant::load_plant_config(sim.plant_path);
    ground_speed_from_plant_ = sim.ground_speed_from_plant;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  if (!plant_.init(plant_config_, error)) return false;
  drivers::UniqueFd a, b;
  int err = 0;
  if (!drivers::make_seqpacket_pair(a, b, err)) {
    *error = std::string("socketpair(AF_UNIX, SOCK_SEQPACKET): ") + std::strerror(err);
    return false;
  }
  node_end_ = std::make_unique<drivers::FdTransport>(std::move(a));
  node_end_->enable_kernel_timestamps();
  plant_end_ = std::make_unique<drivers::FdTransport>(std::move(b));
  return true;
}

void SimCanSource::start() {
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void SimCanSource::poll_inputs(RobotInputs* inputs) {
  plant::RobotInputs in;
  while (inputs_.pop(in)) feed(in, plant_config_, ground_speed_from_plant_, inputs);
}

std::unique_ptr<node::CanSource> open_sim(const std::string& config_path, std::ostream& err) {
  auto sim = std::make_unique<SimCanSource>();
  std::string error;
  SimSettings settings;
  try {
    settings = load_sim_settings(config_path);
  } catch (const ConfigError& e) {
    err << "wtim-node: --sim: " << e.what() << "\n";
    return nullptr;
  }
  if (!sim->init(settings, &error)) {
    err << "wtim-node: --sim: " << error << "\n";
    return nullptr;
  }
  return sim;
}

void SimCanSource::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void SimCanSource::run() {
  TransportSink sink(plant_end_.get());
  double next_input_s = 0.0;
  auto wake = std::chrono::steady_clock::now();
  while (running_.load(std::memory_order_relaxed)) {
    const double now_s = static_cast<double>(realtime_ns()) * 1e-9;
    plant_.step(now_s, sink);
    drivers::CanFrame request;
    while (plant_end_->read(request).status == drivers::ReadStatus::kFrame) plant_.on_frame(request, now_s, sink);
    if (now_s >= next_input_s) {
      next_input_s = now_s + 1.0 / kInputRate_hz;
      if (!inputs_.push(plant_.inputs())) ++input_overflows_;
    }
    wake += kStep;
    std::this_thread::sleep_until(wake);
  }
}

void feed(const plant::RobotInputs& in, const plant::PlantConfig& config, bool with_ground_speed, RobotInputs* inputs) {
  const PlantMessages m = plant_messages(in, config);
  if (with_ground_speed) inputs->on_ground_speed(m.ground_speed);
  for (const drawbar_t& d : m.drawbar) inputs->on_drawbar(d);
  for (const sinkage_t& s : m.sinkage) inputs->on_sinkage(s);
}

}  // namespace wtim::sim
