#include "input/leap_ws/ws_url.hpp"

#include <boost/asio/ip/address.hpp>
#include <cctype>

namespace flowsculpt::input {
namespace {

core::Error url_error(std::string_view text, std::string_view what) {
  std::string shown(text.substr(0, 200));
  for (char& c : shown) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return core::Error{"hand tracker URL '" + shown + "': " + std::string(what)};
}

bool iequals_prefix(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != prefix[i]) return false;
  }
  return true;
}

}  // namespace

std::string WsUrl::str() const {
  const bool v6 = host.find(':') != std::string::npos;
  std::string out = "ws://";
  if (v6) out += '[';
  out += host;
  if (v6) out += ']';
  out += ':';
  out += std::to_string(port);
  out += path;
  return out;
}

core::Result<WsUrl> parse_ws_url(std::string_view text) {
  if (text.empty()) return url_error(text, "empty");
  if (text.size() > 2048) return url_error(text, "longer than 2048 characters");
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7f) {
      return url_error(text, "contains a space, control or non-ASCII character");
    }
  }
  if (iequals_prefix(text, "wss://")) {
    return url_error(text, "wss:// (TLS) is not supported; use ws://");
  }
  if (!iequals_prefix(text, "ws://")) return url_error(text, "must start with ws://");
  std::string_view rest = text.substr(5);

  const std::size_t path_at = rest.find_first_of("/?#");
  std::string_view authority = rest.substr(0, path_at);
  std::string_view path =
      path_at == std::string_view::npos ? std::string_view{} : rest.substr(path_at);
  if (authority.find('@') != std::string_view::npos) {
    return url_error(text, "user information (user@host) is not supported");
  }

  WsUrl url;
  std::string_view host;
  std::string_view port;
  bool has_port = false;
  if (!authority.empty() && authority.front() == '[') {
    const std::size_t close = authority.find(']');
    if (close == std::string_view::npos) return url_error(text, "unterminated [IPv6] address");
    host = authority.substr(1, close - 1);
    std::string_view after = authority.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') return url_error(text, "unexpected text after ']'");
      port = after.substr(1);
      has_port = true;
    }
    if (host.find('%') != std::string_view::npos) {
      return url_error(text, "IPv6 zone ids (%...) are not supported");
    }
    boost::system::error_code ec;
    const auto addr = boost::asio::ip::make_address_v6(std::string(host), ec);
    if (ec)
      return url_error(text, std::string(1, '\'').append(host).append("' is not an IPv6 address"));
    url.host = addr.to_string();
  } else {
    const std::size_t colon = authority.find(':');
    host = authority.substr(0, colon);
    if (colon != std::string_view::npos) {
      port = authority.substr(colon + 1);
      has_port = true;
    }
    if (host.empty()) return url_error(text, "no host");
    std::string lower(host);
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "localhost") {
      url.host = "127.0.0.1";
    } else {
      boost::system::error_code ec;
      const auto addr = boost::asio::ip::make_address_v4(std::string(host), ec);
      if (ec) {
        return url_error(text, "host '" + std::string(host) +
                                   "' is not an IPv4 address, [IPv6] address or localhost "
                                   "(host names are not looked up)");
      }
      url.host = addr.to_string();
    }
  }

  if (has_port) {
    if (port.empty()) return url_error(text, "empty port after ':'");
    if (port.size() > 5)
      return url_error(text, "port '" + std::string(port) + "' out of range 1..65535");
    unsigned value = 0;
    for (char c : port) {
      if (c < '0' || c > '9')
        return url_error(text, "port '" + std::string(port) + "' is not a number");
      value = value * 10 + static_cast<unsigned>(c - '0');
    }
    if (value < 1 || value > 65535) {
      return url_error(text, "port '" + std::string(port) + "' out of range 1..65535");
    }
    url.port = static_cast<std::uint16_t>(value);
  }

  if (path.find('#') != std::string_view::npos)
    return url_error(text, "a #fragment is not allowed");
  // An empty path keeps the default "/".
  if (!path.empty() && path.front() == '?') {
    url.path = std::string(1, '/').append(path);
  } else if (!path.empty()) {
    url.path = std::string(path);
  }
  url.host_header = std::string(authority);
  if (url.host_header.empty()) url.host_header = url.host;
  return url;
}

}  // namespace flowsculpt::input
