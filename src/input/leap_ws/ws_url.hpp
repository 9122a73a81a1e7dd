#pragma once
/// `ws://host:port/path` URLs for the Leap Motion / Ultraleap WebSocket client
/// (docs/leap-websocket.md). Parsed once, before any connection is tried.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::input {

/// The default URL of the Leap service and the Ultraleap Tracking WebSocket server, protocol v6.
inline constexpr std::string_view kLeapDefaultUrl = "ws://127.0.0.1:6437/v6.json";

/// A parsed plain-WebSocket URL. `host` is a numeric address (IPv4 dotted quad or IPv6 without
/// brackets); "localhost" is stored as 127.0.0.1, where the Leap service listens.
struct WsUrl {
  std::string host;         ///< numeric address, e.g. "127.0.0.1" or "::1"
  std::uint16_t port = 80;  ///< 1..65535; 80 when the URL names none (RFC 6455 §3)
  std::string path = "/";   ///< request target: starts with '/', may hold a ?query
  std::string host_header;  ///< the Host header value as written ("127.0.0.1:6437")

  /// The URL written back in canonical form, e.g. "ws://127.0.0.1:6437/v6.json".
  std::string str() const;
};

/// Parses and validates `text`. Accepted: `ws://` (case-insensitive), then an IPv4 address, an
/// IPv6 address in brackets (no %zone id) or `localhost`, an optional `:port` (1..65535), and
/// an optional path of printable ASCII without spaces or a '#fragment'. Refused with a one-line
/// Error that quotes the URL: other schemes (wss:// is not supported), host names (no DNS
/// lookups, so a client can never hang in a resolver), empty or out-of-range ports, control
/// characters.
core::Result<WsUrl> parse_ws_url(std::string_view text);

}  // namespace flowsculpt::input
