#pragma once
/// A small WebSocket server that plays the Leap service's part (docs/leap-websocket.md): for
/// tests, demos and a future `flowsculpt leap-serve`. It listens on 127.0.0.1 only, sends the
/// version message to each client, records what the clients send, and serves a script of
/// messages — a recording's frames, and on purpose also malformed, binary and oversized ones.
///
///   auto frames = load_playback_messages("gun.json");          // LeapJS playback recording
///   auto server = TestWsServer::start({.script = std::move(frames).value(), .interval_s =
///   1/110.}); LeapWsClient::start({.url = "ws://127.0.0.1:" +
///   std::to_string(server.value()->port()) + "/v6.json"});
#include "core/noncopyable.hpp"
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"

namespace flowsculpt::input {

/// One message the server sends.
struct ServedMessage {
  std::string payload;
  bool binary = false;  ///< a binary message (the Leap protocol only uses text)

  static ServedMessage text(std::string s) { return {std::move(s), false}; }
  static ServedMessage bytes(std::string s) { return {std::move(s), true}; }
};

/// Settings of a TestWsServer.
struct TestWsServerOptions {
  /// Port on 127.0.0.1; 0 picks a free one (TestWsServer::port tells which).
  std::uint16_t port = 0;
  /// First message to each client; empty sends none.
  std::string version_message = R"({"serviceVersion":"flowsculpt-test-server","version":6})";
  /// Sent to each client after the version message, in order.
  std::vector<ServedMessage> script;
  /// Pause between script messages [s]; 0 sends them as fast as the socket takes them.
  double interval_s = 0.0;
  /// Start the script only after the client's first message (its {"background": true}).
  bool wait_for_client_message = false;
  /// Start the script again from the top after its last message, until the client leaves.
  bool loop = false;
  /// Read what clients send. false plays a hung service: nothing is read, so pings go
  /// unanswered (and wait_for_client_message never starts the script).
  bool read_client = true;
};

/// The server; runs its own I/O thread. Thread-safe.
class TestWsServer : core::NonCopyable {
 public:
  /// Binds 127.0.0.1:options.port and starts accepting. An Error names the port when it is
  /// taken or the options are invalid.
  static core::Result<std::unique_ptr<TestWsServer>> start(TestWsServerOptions options);
  /// Stops and joins the I/O thread; clients see the connection close.
  ~TestWsServer();

  /// The bound port (stays the same across stop() / restart()).
  std::uint16_t port() const;
  /// "ws://127.0.0.1:<port>/v6.json".
  std::string url() const;

  /// Closes the listening socket and every client connection; the thread keeps running.
  void stop();
  /// Listens again on the same port after stop(). An Error when the port was taken meanwhile.
  core::Status restart();
  /// Closes every client connection but keeps listening (a service that drops its clients).
  void drop_clients();

  /// Sends `message` to every connected client after what is queued for it.
  void send_to_all(ServedMessage message);

  /// WebSocket handshakes accepted since start().
  int connections() const;
  /// Clients connected now.
  int clients() const;
  /// Every text message received from any client, in arrival order.
  std::vector<std::string> received() const;
  /// Script messages (and send_to_all messages) fully written to clients since start().
  std::uint64_t messages_sent() const;

  struct Impl;

 private:
  explicit TestWsServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The frames of a LeapJS playback recording ({"metadata": {...}, "frames": [{...}, ...]}),
/// each re-serialized as one compact JSON text message — what the Leap service would have sent.
/// `name` only labels errors ("gun.json: ...").
core::Result<std::vector<ServedMessage>> playback_messages(std::string_view json_text,
                                                           std::string_view name);

/// Reads `path` and calls playback_messages on its contents.
core::Result<std::vector<ServedMessage>> load_playback_messages(const std::string& path);

}  // namespace flowsculpt::input
