#pragma once
/// A live client of the Leap Motion / Ultraleap WebSocket protocol v6 (docs/leap-websocket.md).
///
/// LeapWsClient owns one I/O thread. It connects to the service (default
/// ws://127.0.0.1:6437/v6.json), reads the version message, sends the configuration messages
/// ({"background": true}, {"focused": true}, {"enableGestures": false}) and then hands every
/// further text message — one tracking frame each — to the consumer through a bounded queue.
/// When the service is absent or goes away it retries with exponential backoff, forever, until
/// the client is destroyed. Nothing here parses frames: the consumer (the Leap frame parser, a
/// recorder) polls the texts from its own thread without blocking:
///
///   auto client = LeapWsClient::start({});           // or {.url = "ws://127.0.0.1:6437/v6.json"}
///   if (!client) { show(client.error().message); }  // a bad URL
///   std::vector<std::string> frames;
///   each UI frame: client.value()->poll(frames);      // oldest first; `frames` is replaced
///                  label(client.value()->status().text);  // "hand tracker: connected"
///
/// Every message is untrusted: binary, oversized and non-object messages are dropped and
/// counted, the queue drops its oldest message when full (a flood costs bounded memory), and a
/// protocol failure (invalid UTF-8, a bad version message) ends the connection, which is then
/// retried. No input ends the thread or throws across this interface.
#include "core/noncopyable.hpp"
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "input/leap_ws/ws_url.hpp"

namespace flowsculpt::input {

/// Where the connection stands; LeapWsStatus::text says it in words for the app.
enum class LeapWsState : std::uint8_t {
  kConnecting,   ///< a TCP connect, WebSocket handshake or version message is under way
  kConnected,    ///< version 6 confirmed; frames are delivered
  kNotFound,     ///< no service (refused, timed out, connection lost); waiting to retry
  kUnsupported,  ///< the service speaks another protocol version; waiting to retry
};

/// Settings of a LeapWsClient. Every value is checked by LeapWsClient::start.
struct LeapWsOptions {
  /// Service URL, parsed by parse_ws_url.
  std::string url{kLeapDefaultUrl};
  /// Send {"background": true}: frames keep coming while another (non-Leap) app has the focus.
  bool background = true;
  /// Send {"focused": true}: ask for the frames as the foreground Leap app (set_focused later).
  bool focused = true;
  /// Sent as {"enableGestures": ...}; flowsculpt recognizes its own gestures, so false.
  bool enable_gestures = false;
  /// Largest text message delivered [bytes], 1 KiB..64 MiB. Larger ones are read to their end,
  /// dropped and counted; the connection goes on.
  std::size_t max_message_bytes = std::size_t{1} << 20;
  /// Queue bound in messages, 1..65536: when full, the oldest queued message is dropped.
  std::size_t queue_capacity = 64;
  /// Queue bound in bytes, ≥ max_message_bytes: the oldest messages are dropped to stay under.
  std::size_t queue_max_bytes = std::size_t{16} << 20;
  /// First retry delay after a failure [s], 0.001..60; doubles per consecutive failure.
  double backoff_initial_s = 0.25;
  /// Longest retry delay [s], ≥ backoff_initial_s, ≤ 600.
  double backoff_max_s = 4.0;
  /// Limit for the TCP connect, the WebSocket handshake and the version message [s], 0.05..60.
  double connect_timeout_s = 3.0;
  /// A connection with nothing received for this long is closed and retried [s], 0.1..3600; a
  /// WebSocket ping goes out at half of it, so a silent but live service is kept.
  double idle_timeout_s = 10.0;
};

/// Counters since start(); they only grow.
struct LeapWsCounters {
  std::uint64_t attempts = 0;            ///< TCP connects tried
  std::uint64_t connections = 0;         ///< connections that reached kConnected
  std::uint64_t disconnects = 0;         ///< connections (of any stage) that ended with an error
  std::uint64_t messages = 0;            ///< text messages queued for poll() (frames and others)
  std::uint64_t events = 0;              ///< {"event": ...} messages (device state; not queued)
  std::uint64_t bytes = 0;               ///< payload bytes of every message read
  std::uint64_t dropped_queue_full = 0;  ///< queued messages dropped for a newer one
  std::uint64_t dropped_oversized = 0;   ///< text messages over max_message_bytes
  std::uint64_t dropped_binary = 0;      ///< binary messages (the protocol is JSON text)
  std::uint64_t dropped_not_json = 0;    ///< text that is not a JSON object ({…})
  std::uint64_t protocol_errors = 0;     ///< connections ended by a protocol violation

  /// Sum of every dropped_* counter.
  std::uint64_t dropped() const {
    return dropped_queue_full + dropped_oversized + dropped_binary + dropped_not_json;
  }
};

/// A snapshot of the client for the UI, taken by LeapWsClient::status().
struct LeapWsStatus {
  LeapWsState state = LeapWsState::kConnecting;
  /// One line for the app: "hand tracker: connecting to ws://127.0.0.1:6437/v6.json",
  /// "hand tracker: connected (service 2.3.1)", "hand tracker: connected, no device streaming",
  /// "hand tracker: not found (retrying in 2 s)", "hand tracker: unsupported protocol version 4
  /// (retrying in 4 s)".
  std::string text;
  /// Why the last connection ended or failed ("connection refused", "end of stream",
  /// "invalid UTF-8 in a text message", ...); empty before the first failure.
  std::string reason;
  /// The last dropped message, in words ("dropped a binary message of 12 bytes"); empty if none.
  std::string last_warning;
  /// "serviceVersion" of the version message of the current or last connection.
  std::string service_version;
  /// "version" of that message; 0 before the first one.
  int protocol_version = 0;
  /// Delay before the next attempt [s] while kNotFound / kUnsupported, else 0.
  double retry_in_s = 0.0;
  /// From the last {"event": {"type": "deviceEvent", "state": {"streaming": …}}} of this
  /// connection; empty when the service has not said.
  std::optional<bool> device_streaming;
  LeapWsCounters counters;
};

/// The client. Thread-safe: poll(), status(), set_focused() may be called from any thread.
class LeapWsClient : core::NonCopyable {
 public:
  /// Validates `options` (the URL first) and starts the I/O thread, which begins connecting at
  /// once. An Error names the bad URL or option; it is never a connection problem (those show
  /// in status() and are retried).
  static core::Result<std::unique_ptr<LeapWsClient>> start(LeapWsOptions options);

  /// Stops the I/O thread and closes the connection; returns promptly whether the service is
  /// talking, silent or gone.
  ~LeapWsClient();

  /// Moves every queued message, oldest first, into `out` (its previous contents are
  /// discarded; its capacity is reused) and returns how many. Never blocks on the network.
  std::size_t poll(std::vector<std::string>& out);

  /// Current state, texts and counters.
  LeapWsStatus status() const;

  /// The parsed URL this client connects to.
  const WsUrl& url() const;

  /// Sends {"focused": value} now if connected, and on every later connection.
  void set_focused(bool value);

  struct Impl;

 private:
  explicit LeapWsClient(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The app's words for a state without details: "connecting", "connected", "not found",
/// "unsupported protocol".
std::string_view to_string(LeapWsState state);

}  // namespace flowsculpt::input
