#include "flatflight/bridge/link.h"

#include <poll.h>

#include <algorithm>
#include <cmath>

#include "flatflight/bridge/serial_link.h"
#include "flatflight/bridge/udp_link.h"
#include "flatflight/core/errors.h"
#include "link_internal.h"

namespace flatflight::bridge {

bool wait_readable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
  return ::poll(&p, 1, ms) > 0 && (p.revents & POLLIN) != 0;
}

bool wait_any(std::initializer_list<int> fds, double timeout_s) {
  pollfd p[4];
  nfds_t n = 0;
  for (int fd : fds)
    if (fd >= 0 && n < 4) p[n++] = {fd, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
  if (::poll(p, n, ms) <= 0) return false;
  for (nfds_t i = 0; i < n; ++i)
    if (p[i].revents & (POLLIN | POLLHUP | POLLERR)) return true;
  return false;
}

std::unique_ptr<Link> open_link(const std::string& url, const std::string& flag) {
  if (url.rfind("serial://", 0) == 0) return std::make_unique<SerialLink>(url, flag);
  if (url.rfind("udp", 0) == 0) return std::make_unique<UdpLink>(url, flag);
  throw ConfigError(flag + " = '" + url.substr(0, 80) +
                    "' is not allowed: use udpin://HOST:PORT, udpout://HOST:PORT, "
                    "udp://HOST:PORT or serial:///PATH[:BAUD]");
}

}  // namespace flatflight::bridge
