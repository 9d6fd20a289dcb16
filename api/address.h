// HOST:PORT addresses as palletd's --listen and palletctl's --server take
// them: a port of `min_port`-65535 (gRPC would wrap a larger one), an IPv6
// host in brackets ([::1]:50051), or a unix: / unix-abstract: address. With
// `allow_scheme`, gRPC target schemes (dns:///, ipv4:, ipv6:) may come first.
#pragma once

#include <algorithm>
#include <string>

namespace palletplan {

// "" when `address` is fine, else what is wrong with it.
inline std::string AddressProblem(const std::string& address, int min_port, bool allow_scheme) {
  if (address.rfind("unix:", 0) == 0 || address.rfind("unix-abstract:", 0) == 0) return "";
  const size_t colon = address.rfind(':');
  const std::string port = colon == std::string::npos ? "" : address.substr(colon + 1);
  const std::string host = colon == std::string::npos ? address : address.substr(0, colon);
  const bool schemed = allow_scheme && (address.find("://") != std::string::npos ||
                                        address.rfind("ipv4:", 0) == 0 ||
                                        address.rfind("ipv6:", 0) == 0);
  if (!schemed && host.find(':') != std::string::npos && host.front() != '[') {
    return "an IPv6 host goes in brackets, [::1]:50051, got \"" + address + "\"";
  }
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
      std::stoi(port) < min_port || std::stoi(port) > 65535) {
    return "must be HOST:PORT with a port of " + std::to_string(min_port) + "-65535, got \"" +
           address + "\"";
  }
  return "";
}

}  // namespace palletplan
