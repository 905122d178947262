#include "wtim/drivers/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>

namespace wtim::drivers {

namespace {

const char* step_description(CanOpenStep step) {
  switch (step) {
    case CanOpenStep::kBadInterfaceName: return "invalid interface name";
    case CanOpenStep::kSocket: return "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed";
    case CanOpenStep::kInterfaceIndex: return "no such network interface";
    case CanOpenStep::kFilters: return "setting the receive filters (CAN_RAW_FILTER) failed";
    case CanOpenStep::kErrorMask: return "setting the error-frame mask (CAN_RAW_ERR_FILTER) failed";
    case CanOpenStep::kOptions: return "setting a CAN_RAW socket option failed";
    case CanOpenStep::kBind: return "bind() to the interface failed";
  }
  return "failed";
}

const char* hint(const CanOpenError& error) {
  if (error.step == CanOpenStep::kSocket && error.sys_errno == EAFNOSUPPORT) {
    return "this kernel has no SocketCAN (CONFIG_CAN/CAN_RAW); load the can and can-raw modules, "
           "or use a candump log (--replay) or the in-process transport (--sim)";
  }
  if (error.step == CanOpenStep::kInterfaceIndex) {
    return "check `ip link show`; for a virtual bus: ip link add dev vcan0 type vcan && ip link set up vcan0";
  }
  if (error.step == CanOpenStep::kBind && error.sys_errno == ENETDOWN) {
    return "bring the interface up: ip link set up <interface>";
  }
  return nullptr;
}

// Each configuration step returns 0 or the errno; open() maps that to a step.
int apply_filters(int fd, const std::vector<CanFilter>& filters) {
  if (filters.empty()) return 0;  // the kernel's default filter passes everything
  std::vector<struct can_filter> raw(filters.size());
  for (std::size_t i = 0; i < filters.size(); ++i) {
    const CanFilter& f = filters[i];
    const canid_t width_mask = f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
    // Including EFF and RTR in the mask makes a standard-id filter reject
    // extended frames and RTR requests with the same low bits.
    raw[i].can_id = (f.id & width_mask) | (f.extended ? CAN_EFF_FLAG : 0);
    raw[i].can_mask = (f.mask & width_mask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  const auto bytes = static_cast<socklen_t>(raw.size() * sizeof(struct can_filter));
  return ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, raw.data(), bytes) == 0 ? 0 : errno;
}

int set_int_option(int fd, int level, int name, int value) {
  return ::setsockopt(fd, level, name, &value, sizeof(value)) == 0 ? 0 : errno;
}

// CAN FD is possible only if the interface's MTU is CANFD_MTU.
bool interface_offers_fd(int fd, const char* name) {
  struct ifreq ifr;
  std::memset(&ifr, 0, sizeof(ifr));
  std::strncpy(ifr.ifr_name, name, IFNAMSIZ - 1);
  return ::ioctl(fd, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == static_cast<int>(CANFD_MTU);
}

}  // namespace

std::string CanOpenError::message() const {
  std::string text = "cannot open CAN interface '" + interface_name + "': " + step_description(step);
  if (sys_errno != 0) {
    text += ": ";
    text += std::strerror(sys_errno);
    if (sys_errno == EAFNOSUPPORT) text += " (EAFNOSUPPORT)";
  }
  if (const char* h = hint(*this)) {
    text += "; ";
    text += h;
  }
  return text;
}

std::optional<CanSocket> CanSocket::open(const CanSocketOptions& options, CanOpenError& error) {
  error = CanOpenError{};
  error.interface_name = options.interface_name;
  auto fail = [&error](CanOpenStep step, int err) -> std::optional<CanSocket> {
    error.step = step;
    error.sys_errno = err;
    return std::nullopt;
  };
  const std::string& name = options.interface_name;
  if (name.empty() || name.size() >= IFNAMSIZ) return fail(CanOpenStep::kBadInterfaceName, 0);

  UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW));
  if (!fd.valid()) return fail(CanOpenStep::kSocket, errno);

  const unsigned int index = ::if_nametoindex(name.c_str());
  if (index == 0) return fail(CanOpenStep::kInterfaceIndex, errno);

  if (int err = apply_filters(fd.get(), options.filters)) return fail(CanOpenStep::kFilters, err);
  const int error_mask = static_cast<int>(options.error_mask & CAN_ERR_MASK);
  if (int err = set_int_option(fd.get(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, error_mask)) {
    return fail(CanOpenStep::kErrorMask, err);
  }
  if (int err = set_int_option(fd.get(), SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options.receive_own_messages ? 1 : 0)) {
    return fail(CanOpenStep::kOptions, err);
  }
  if (options.receive_buffer_bytes < 0) return fail(CanOpenStep::kOptions, EINVAL);
  // SO_RCVBUFFORCE passes net.core.rmem_max where we may (CAP_NET_ADMIN);
  // elsewhere SO_RCVBUF gets what rmem_max allows.
  if (options.receive_buffer_bytes > 0 &&
      set_int_option(fd.get(), SOL_SOCKET, SO_RCVBUFFORCE, options.receive_buffer_bytes) != 0) {
    if (int err = set_int_option(fd.get(), SOL_SOCKET, SO_RCVBUF, options.receive_buffer_bytes)) {
      return fail(CanOpenStep::kOptions, err);
    }
  }
  bool fd_frames = false;
  if (options.enable_fd && interface_offers_fd(fd.get(), name.c_str())) {
    fd_frames = set_int_option(fd.get(), SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1) == 0;
  }

  struct sockaddr_can addr;
  std::memset(&addr, 0, sizeof(addr));
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd.get(), reinterpret_cast<struct sockaddr*>(&addr), sizeof(addr)) != 0) {
    return fail(CanOpenStep::kBind, errno);
  }

  FdTransport transport(std::move(fd), fd_frames);
  if (options.kernel_timestamps) transport.enable_kernel_timestamps();
  if (!transport.enable_drop_count()) return fail(CanOpenStep::kOptions, errno);
  return CanSocket(std::move(transport), name);
}

}  // namespace wtim::drivers
