// Live LCM for Python: Debian has no Python LCM package, so the extension
// wraps liblcm's C API.  Messages travel as bytes; wtim.lcm encodes and
// decodes them with the lcm-gen types of wtim.msg.
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace wtim::python {

namespace {
class LcmCore {
 public:
  explicit LcmCore(const std::string& url) : lcm_(lcm_create(url.empty() ? nullptr : url.c_str())) {
    if (lcm_ == nullptr) throw py::value_error("LCM: cannot open url '" + url + "'");
  }
  ~LcmCore() {
    for (auto& s : subscriptions_) lcm_unsubscribe(lcm_, s->subscription);
    lcm_destroy(lcm_);
  }
  LcmCore(const LcmCore&) = delete;
  LcmCore& operator=(const LcmCore&) = delete;

  void publish(const std::string& channel, const py::bytes& data) {
    const std::string buf = data;
    if (lcm_publish(lcm_, channel.c_str(), buf.data(), static_cast<unsigned>(buf.size())) != 0) {
      throw py::value_error("LCM: publishing on '" + channel + "' failed");
    }
  }

  /// callback(channel: str, data: bytes, recv_utime: int), called from handle().
  void subscribe(const std::string& channel, py::function callback) {
    auto s = std::make_unique<Subscription>();
    s->callback = std::move(callback);
    s->owner = this;
    s->subscription = lcm_subscribe(lcm_, channel.c_str(), &LcmCore::dispatch, s.get());
    if (s->subscription == nullptr) throw py::value_error("LCM: cannot subscribe to '" + channel + "'");
    subscriptions_.push_back(std::move(s));
  }

  /// Waits up to timeout_s for a message and dispatches it; False on timeout.
  /// The GIL is released while waiting; a callback's exception is raised here.
  bool handle(double timeout_s) {
    int rc = 0;
    {
      py::gil_scoped_release release;
      rc = lcm_handle_timeout(lcm_, static_cast<int>(timeout_s * 1000.0));
    }
    if (pending_) {
      py::error_already_set e = std::move(*pending_);
      pending_.reset();
      throw e;
    }
    if (rc < 0) throw py::value_error("LCM: handle failed");
    return rc > 0;
  }

 private:
  struct Subscription {
    py::function callback;
    lcm_subscription_t* subscription = nullptr;
    LcmCore* owner = nullptr;
  };

  static void dispatch(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
    auto* s = static_cast<Subscription*>(user);
    py::gil_scoped_acquire acquire;
    try {
      s->callback(std::string(channel), py::bytes(static_cast<const char*>(rbuf->data), rbuf->data_size),
                  rbuf->recv_utime);
    } catch (py::error_already_set& e) {
      if (s->owner != nullptr && !s->owner->pending_) s->owner->pending_ = std::make_unique<py::error_already_set>(e);
    }
  }

  lcm_t* lcm_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::unique_ptr<py::error_already_set> pending_;
};
}  // namespace

void register_lcm(py::module_& m) {
  py::class_<LcmCore>(m, "LcmCore")
      .def(py::init<const std::string&>(), py::arg("url"))
      .def("publish", &LcmCore::publish, py::arg("channel"), py::arg("data"))
      .def("subscribe", &LcmCore::subscribe, py::arg("channel"), py::arg("callback"))
      .def("handle", &LcmCore::handle, py::arg("timeout_s"));
}

}  // namespace wtim::python
