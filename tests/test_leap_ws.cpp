// The live Leap Motion / Ultraleap WebSocket v6 client against the test server on 127.0.0.1:
// frames arrive complete and in order, the handshake messages go out, every kind of bad
// message is dropped and counted without ending the connection (or, for protocol violations,
// with a clean reconnect), the queue bound holds under a flood, and the client finds the
// service again after it restarts. Conditions are waited for with a generous deadline; nothing
// here measures time.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "input/leap_ws/leap_ws_client.hpp"
#include "input/leap_ws/message_text.hpp"
#include "input/leap_ws/test_ws_server.hpp"
#include "input/leap_ws/ws_url.hpp"

namespace flowsculpt::input {
void PrintTo(LeapWsState s, std::ostream* os) { *os << to_string(s); }
}  // namespace flowsculpt::input

namespace {

using namespace flowsculpt::input;

/// Polls `cond` until it holds or 10 s have passed (a deadline for a stuck test, not a timing).
template <class F>
bool eventually(F cond) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!cond()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

std::unique_ptr<TestWsServer> serve(TestWsServerOptions o) {
  auto s = TestWsServer::start(std::move(o));
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s ? std::move(s).value() : nullptr;
}

std::unique_ptr<LeapWsClient> connect(LeapWsOptions o) {
  auto c = LeapWsClient::start(std::move(o));
  EXPECT_TRUE(c.ok()) << c.error().message;
  return c ? std::move(c).value() : nullptr;
}

/// Options for a client of `url` that retries every 10..20 ms (the tests of failing services).
LeapWsOptions retrying_fast(const std::string& url) {
  return {.url = url, .backoff_initial_s = 0.01, .backoff_max_s = 0.02};
}

/// Collects what the client delivers across polls.
struct Inbox {
  std::vector<std::string> all;
  std::vector<std::string> scratch;
  void drain(LeapWsClient& c) {
    c.poll(scratch);
    for (auto& m : scratch) all.push_back(std::move(m));
  }
  /// Drains `c` until at least `n` messages have come; false if they do not within 10 s.
  bool until(LeapWsClient& c, std::size_t n) {
    return eventually([&] {
      drain(c);
      return all.size() >= n;
    });
  }
};

std::vector<ServedMessage> synthetic_frames(int n, int first_id = 0) {
  std::vector<ServedMessage> out;
  for (int i = 0; i < n; ++i) {
    const int id = first_id + i;
    out.push_back(ServedMessage::text(
        "{\"currentFrameRate\":110.0,\"hands\":[],\"id\":" + std::to_string(id) +
        ",\"pointables\":[],\"timestamp\":" + std::to_string(1000000 + 9000 * id) + "}"));
  }
  return out;
}

std::vector<std::string> payloads(const std::vector<ServedMessage>& m) {
  std::vector<std::string> out;
  out.reserve(m.size());
  for (const auto& x : m) out.push_back(x.payload);
  return out;
}

/// A port with nothing listening on it: the server's ephemeral port after it is gone.
std::uint16_t free_port() {
  auto s = serve({});
  return s ? s->port() : 1;
}

// --- URL and message shape ---------------------------------------------------------------

TEST(LeapWsUrl, ParsesTheServiceUrlAndRefusesBadOnes) {
  auto u = parse_ws_url("ws://127.0.0.1:6437/v6.json");
  ASSERT_TRUE(u.ok()) << u.error().message;
  EXPECT_EQ(u.value().host, "127.0.0.1");
  EXPECT_EQ(u.value().port, 6437);
  EXPECT_EQ(u.value().path, "/v6.json");
  EXPECT_EQ(u.value().str(), "ws://127.0.0.1:6437/v6.json");

  auto l = parse_ws_url("WS://localhost:6437");
  ASSERT_TRUE(l.ok()) << l.error().message;
  EXPECT_EQ(l.value().host, "127.0.0.1");
  EXPECT_EQ(l.value().path, "/");

  auto v6 = parse_ws_url("ws://[::1]:9000/v6.json?x=1");
  ASSERT_TRUE(v6.ok()) << v6.error().message;
  EXPECT_EQ(v6.value().host, "::1");
  EXPECT_EQ(v6.value().port, 9000);
  EXPECT_EQ(v6.value().path, "/v6.json?x=1");
  EXPECT_EQ(parse_ws_url("ws://10.0.0.2/").value().port, 80);
  EXPECT_EQ(parse_ws_url(flowsculpt::input::kLeapDefaultUrl).value().str(),
            flowsculpt::input::kLeapDefaultUrl);

  struct Bad {
    const char* url;
    const char* says;
  };
  for (const Bad& b :
       {Bad{"", "empty"}, Bad{"http://127.0.0.1:6437/", "must start with ws://"},
        Bad{"wss://127.0.0.1:6436/v6.json", "not supported"}, Bad{"ws://:6437/", "no host"},
        Bad{"ws://leap.example.com:6437/", "host names"}, Bad{"ws://127.0.0.1:0/", "out of range"},
        Bad{"ws://127.0.0.1:99999/", "out of range"}, Bad{"ws://127.0.0.1:64x/", "not a number"},
        Bad{"ws://127.0.0.1:/", "empty port"}, Bad{"ws://[::1/", "unterminated"},
        Bad{"ws://127.0.0.1:6437/v6 .json", "space"},
        Bad{"ws://127.0.0.1:6437/v6.json#top", "fragment"},
        Bad{"ws://user@127.0.0.1:6437/", "user information"},
        Bad{"ws://300.1.1.1:6437/", "not an IPv4 address"},
        Bad{"ws://[fe80::1%eth0]:6437/", "zone ids"}}) {
    auto r = parse_ws_url(b.url);
    ASSERT_FALSE(r.ok()) << b.url;
    EXPECT_NE(r.error().message.find(b.says), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().message.rfind("hand tracker URL '", 0), 0u) << r.error().message;
  }
}

// The fuzz corpus doubles as a test: ok_*.txt parse, every other seed fails in one line.
TEST(LeapWsUrl, FuzzCorpus) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FLOWSCULPT_SOURCE_DIR) / "tests" / "fuzz" / "corpus_ws_url";
  int seen = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto r = parse_ws_url(text);
    const bool ok = entry.path().filename().string().rfind("ok_", 0) == 0;
    EXPECT_EQ(r.ok(), ok) << entry.path() << (r.ok() ? "" : ": " + r.error().message);
    if (!r.ok()) {
      EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    }
    ++seen;
  }
  EXPECT_GE(seen, 8);
}

TEST(LeapWsUrl, ClientRefusesABadUrlOrOptionWithAnError) {
  auto c = LeapWsClient::start({.url = "tcp://127.0.0.1:6437"});
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("must start with ws://"), std::string::npos);
  auto q = LeapWsClient::start({.queue_capacity = 0});
  ASSERT_FALSE(q.ok());
  EXPECT_NE(q.error().message.find("queue_capacity"), std::string::npos);
  auto b = LeapWsClient::start({.backoff_initial_s = 1.0, .backoff_max_s = 0.5});
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("backoff_max_s"), std::string::npos);
}

TEST(LeapWsMessage, ClassifiesByShapeOnly) {
  EXPECT_EQ(classify_message(R"({"id":1,"hands":[]})"), MessageClass::kObject);
  EXPECT_EQ(classify_message(" \n{\"id\":NaN}\r\n"), MessageClass::kObject);  // the parser's call
  EXPECT_EQ(classify_message(R"({ "event": {"type":"deviceEvent"}})"), MessageClass::kEvent);
  EXPECT_EQ(classify_message(""), MessageClass::kNotObject);
  EXPECT_EQ(classify_message("{"), MessageClass::kNotObject);
  EXPECT_EQ(classify_message("[1,2]"), MessageClass::kNotObject);
  EXPECT_EQ(classify_message("not json"), MessageClass::kNotObject);
  EXPECT_EQ(classify_message("{\"id\":1"), MessageClass::kNotObject);
}

// --- frames --------------------------------------------------------------------------------

TEST(LeapWsClient, ReceivesSyntheticFramesInOrderAfterSendingBackground) {
  const auto frames = synthetic_frames(500);
  auto server = serve({.script = frames, .wait_for_client_message = true});
  ASSERT_TRUE(server);
  auto client = connect({.url = server->url(), .queue_capacity = 1024});
  ASSERT_TRUE(client);

  Inbox in;
  ASSERT_TRUE(in.until(*client, frames.size()))
      << "received " << in.all.size() << " of " << frames.size();
  EXPECT_EQ(in.all, payloads(frames));

  const LeapWsStatus st = client->status();
  EXPECT_EQ(st.state, LeapWsState::kConnected);
  EXPECT_EQ(st.text, "hand tracker: connected (service flowsculpt-test-server)");
  EXPECT_EQ(st.protocol_version, 6);
  EXPECT_EQ(st.counters.connections, 1u);
  EXPECT_EQ(st.counters.messages, frames.size());
  EXPECT_EQ(st.counters.dropped(), 0u);

  // The script waited for the client's first message; it is the background request.
  ASSERT_TRUE(eventually([&] { return server->received().size() >= 3; }));
  const auto got = server->received();
  EXPECT_EQ(got[0], R"({"background": true})");
  EXPECT_EQ(got[1], R"({"focused": true})");
  EXPECT_EQ(got[2], R"({"enableGestures": false})");

  client->set_focused(false);
  ASSERT_TRUE(eventually([&] { return server->received().size() >= 4; }));
  EXPECT_EQ(server->received()[3], R"({"focused": false})");
}

TEST(LeapWsClient, ReceivesTheGunRecordingInOrder) {
  const std::string path = std::string(FLOWSCULPT_SHARED_DATA_DIR) + "/leap/gun.json";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "recording " << path << " not found (../shared/data is not checked out)";
  }
  auto frames = flowsculpt::input::load_playback_messages(path);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames.value().size(), 134u);  // metadata.frames of gun.json
  auto server = serve({.script = frames.value(), .interval_s = 0.001});
  ASSERT_TRUE(server);
  auto client = connect({.url = server->url(), .queue_capacity = 256});
  ASSERT_TRUE(client);

  Inbox in;
  ASSERT_TRUE(in.until(*client, frames.value().size())) << "received " << in.all.size();
  EXPECT_EQ(in.all, payloads(frames.value()));
  EXPECT_NE(in.all.front().find("\"id\":76910"), std::string::npos);  // the first frame's id
  EXPECT_EQ(client->status().counters.dropped(), 0u);
}

TEST(LeapWsClient, PlaybackMessagesReportBadRecordings) {
  using flowsculpt::input::playback_messages;
  auto a = playback_messages("{\"frames\": [\n{\"id\": 1},\n oops]}", "r.json");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("r.json:3:"), std::string::npos) << a.error().message;
  auto b = playback_messages(R"({"metadata": {}})", "r.json");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("no \"frames\""), std::string::npos);
  auto c = playback_messages(R"({"frames": [{"id": 1}, [1, 2]]})", "r.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("frames[1]"), std::string::npos);
  auto d = playback_messages(R"({"frames": [{"id": 1, "hands": []}]})", "r.json");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value()[0].payload, R"({"hands":[],"id":1})");
}

// --- untrusted input ----------------------------------------------------------------------

TEST(LeapWsClient, DropsAndCountsMalformedBinaryAndOversizedMessagesAndStaysConnected) {
  const std::string big = "{\"id\":7,\"pad\":\"" + std::string(3u << 20, 'x') + "\"}";  // 3 MiB
  std::vector<ServedMessage> script = {
      ServedMessage::text(R"({"id":1,"hands":[]})"),
      ServedMessage::text("not json at all"),
      ServedMessage::bytes(std::string("\x00\x01\x02\xff", 4)),
      ServedMessage::text(big),
      ServedMessage::text(""),
      ServedMessage::text("[1,2,3]"),
      ServedMessage::text(
          R"({"event":{"state":{"attached":true,"id":"LP1","streaming":false,"type":"Peripheral"},"type":"deviceEvent"}})"),
      ServedMessage::text(R"({"id":2,"palmPosition":[NaN,1e999,0]})"),  // shape ok: parser's job
      ServedMessage::bytes(std::string(2u << 20, '\x7f')),              // oversized binary
      ServedMessage::text(R"({"id":3,"hands":[]})"),
  };
  auto server = serve({.script = script});
  ASSERT_TRUE(server);
  auto client = connect({.url = server->url()});
  ASSERT_TRUE(client);

  Inbox in;
  ASSERT_TRUE(in.until(*client, 3))
      << "received " << in.all.size() << "; status: " << client->status().text;
  ASSERT_EQ(in.all.size(), 3u);
  EXPECT_EQ(in.all[0], script[0].payload);
  EXPECT_EQ(in.all[1], script[7].payload);
  EXPECT_EQ(in.all[2], script[9].payload);

  const LeapWsStatus st = client->status();
  EXPECT_EQ(st.state, LeapWsState::kConnected) << st.reason;
  EXPECT_EQ(st.counters.connections, 1u);
  EXPECT_EQ(st.counters.dropped_not_json, 3u);
  EXPECT_EQ(st.counters.dropped_binary, 2u);  // the big binary counts as binary
  EXPECT_EQ(st.counters.dropped_oversized, 1u);
  EXPECT_EQ(st.counters.events, 1u);
  EXPECT_EQ(st.counters.messages, 3u);
  EXPECT_EQ(st.device_streaming, std::optional<bool>(false));
  EXPECT_EQ(st.text, "hand tracker: connected, no device streaming");
  EXPECT_FALSE(st.last_warning.empty());

  server->send_to_all(ServedMessage::text(
      R"({"event":{"state":{"attached":true,"streaming":true},"type":"deviceEvent"}})"));
  ASSERT_TRUE(eventually([&] { return client->status().counters.events == 2; }));
  EXPECT_EQ(client->status().text, "hand tracker: connected (service flowsculpt-test-server)");
}

TEST(LeapWsClient, FloodKeepsTheNewestFramesWithinTheQueueBound) {
  constexpr int kFrames = 20000;
  auto server = serve({.script = synthetic_frames(kFrames)});
  ASSERT_TRUE(server);
  auto client = connect({.url = server->url(), .queue_capacity = 64});
  ASSERT_TRUE(client);
  // Nobody polls while the flood arrives.
  ASSERT_TRUE(eventually([&] { return client->status().counters.messages == kFrames; }))
      << client->status().counters.messages;
  std::vector<std::string> out;
  ASSERT_EQ(client->poll(out), 64u);
  for (int i = 0; i < 64; ++i) {
    const std::string id = "\"id\":" + std::to_string(kFrames - 64 + i) + ",";
    EXPECT_NE(out[static_cast<std::size_t>(i)].find(id), std::string::npos) << out[i];
  }
  const LeapWsStatus st = client->status();
  EXPECT_EQ(st.counters.dropped_queue_full, static_cast<std::uint64_t>(kFrames - 64));
  EXPECT_NE(st.last_warning.find("fell behind"), std::string::npos) << st.last_warning;
  EXPECT_EQ(client->poll(out), 0u);
  EXPECT_EQ(st.state, LeapWsState::kConnected);
}

TEST(LeapWsClient, InvalidUtf8EndsTheConnectionAndTheClientReconnects) {
  auto server = serve({.script = {ServedMessage::text(R"({"id":1})"),
                                  ServedMessage::text("{\"id\":\"\xff\xfe\"}")}});
  ASSERT_TRUE(server);
  auto client = connect({.url = server->url(), .backoff_initial_s = 0.01, .backoff_max_s = 0.05});
  ASSERT_TRUE(client);
  ASSERT_TRUE(eventually([&] {
    const auto c = client->status().counters;
    return c.connections >= 2 && c.protocol_errors >= 1;
  })) << client->status().reason;
  std::vector<std::string> out;
  client->poll(out);
  ASSERT_FALSE(out.empty());
  for (const auto& m : out) EXPECT_EQ(m, R"({"id":1})");  // the bad one never surfaces
}

// --- connection life ----------------------------------------------------------------------

TEST(LeapWsClient, ReconnectsAfterTheServerStopsAndRestartsOnTheSamePort) {
  auto server = serve({.script = synthetic_frames(10)});
  ASSERT_TRUE(server);
  const std::uint16_t port = server->port();
  auto client = connect({.url = server->url(), .backoff_initial_s = 0.02, .backoff_max_s = 0.2});
  ASSERT_TRUE(client);
  Inbox in;
  ASSERT_TRUE(in.until(*client, 10));
  EXPECT_EQ(client->status().state, LeapWsState::kConnected);

  server->stop();
  ASSERT_TRUE(eventually([&] { return client->status().state == LeapWsState::kNotFound; }));
  LeapWsStatus st = client->status();
  EXPECT_EQ(st.text.rfind("hand tracker: not found (retrying in ", 0), 0u) << st.text;
  EXPECT_GT(st.retry_in_s, 0.0);
  EXPECT_LE(st.retry_in_s, 0.2);
  EXPECT_FALSE(st.reason.empty());
  // Retries go on while nothing listens.
  const auto attempts = st.counters.attempts;
  ASSERT_TRUE(eventually([&] { return client->status().counters.attempts >= attempts + 2; }));

  const auto restarted = server->restart();
  ASSERT_TRUE(restarted.ok()) << restarted.error().message;
  EXPECT_EQ(server->port(), port);
  ASSERT_TRUE(in.until(*client, 20)) << client->status().text;
  st = client->status();
  EXPECT_EQ(st.state, LeapWsState::kConnected);
  EXPECT_EQ(st.counters.connections, 2u);
  EXPECT_EQ(st.counters.disconnects, 1u);
  EXPECT_EQ(server->connections(), 2);
  EXPECT_EQ(in.all, [] {
    auto p = payloads(synthetic_frames(10));
    const auto once = p;
    p.insert(p.end(), once.begin(), once.end());
    return p;
  }());

  server->drop_clients();  // a service that drops its clients but keeps listening
  ASSERT_TRUE(eventually([&] { return client->status().counters.connections == 3; }));
}

TEST(LeapWsClient, NothingListeningMeansNotFoundAndRetriesWithBackoff) {
  const std::uint16_t port = free_port();
  auto client = connect({.url = "ws://127.0.0.1:" + std::to_string(port) + "/v6.json",
                         .backoff_initial_s = 0.005,
                         .backoff_max_s = 0.04});
  ASSERT_TRUE(client);
  double max_retry = 0.0;
  ASSERT_TRUE(eventually([&] {
    const LeapWsStatus st = client->status();
    max_retry = std::max(max_retry, st.retry_in_s);
    return st.counters.attempts >= 6 && st.state == LeapWsState::kNotFound;
  }));
  const LeapWsStatus st = client->status();
  EXPECT_EQ(st.counters.connections, 0u);
  EXPECT_EQ(st.reason, "connect: connection refused");
  EXPECT_EQ(st.text.rfind("hand tracker: not found (retrying in ", 0), 0u) << st.text;
  EXPECT_LE(max_retry, 0.04);
  // After 6 failures the delay has doubled up to its cap.
  ASSERT_TRUE(eventually([&] { return client->status().retry_in_s == 0.04; }));
}

TEST(LeapWsClient, AnotherProtocolVersionIsReportedAndRetried) {
  auto server = serve({.version_message = R"({"serviceVersion":"1.2.0","version":4})",
                       .script = synthetic_frames(3)});
  ASSERT_TRUE(server);
  auto client = connect(retrying_fast(server->url()));
  ASSERT_TRUE(client);
  ASSERT_TRUE(eventually([&] { return server->connections() >= 2; }));
  ASSERT_TRUE(eventually([&] { return client->status().state == LeapWsState::kUnsupported; }));
  const LeapWsStatus st = client->status();
  EXPECT_EQ(st.protocol_version, 4);
  EXPECT_EQ(st.text.rfind("hand tracker: unsupported protocol version 4 (retrying in ", 0), 0u)
      << st.text;
  EXPECT_EQ(st.counters.connections, 0u);
  std::vector<std::string> out;
  EXPECT_EQ(client->poll(out), 0u);  // frames of a wrong protocol are never delivered
}

TEST(LeapWsClient, AMissingOrGarbledVersionMessageIsAProtocolErrorAndRetried) {
  for (const std::string& version :
       {std::string(), std::string("hello"), std::string("{\"v\":6}")}) {
    auto server = serve({.version_message = version, .script = {}});
    ASSERT_TRUE(server);
    LeapWsOptions options = retrying_fast(server->url());
    options.connect_timeout_s = 0.1;
    auto client = connect(options);
    ASSERT_TRUE(client);
    ASSERT_TRUE(eventually([&] {
      const auto st = client->status();
      return st.counters.protocol_errors >= 2 && st.state != LeapWsState::kConnected;
    })) << "version message '"
        << version << "': " << client->status().reason;
    EXPECT_EQ(client->status().counters.connections, 0u);
  }
}

TEST(LeapWsClient, AHungServiceIsDetectedByTheIdleTimeoutAndRetried) {
  // The server sends the version message and one frame, then neither sends nor reads: the
  // client's keep-alive ping goes unanswered and the idle timeout ends the connection.
  auto server = serve({.script = synthetic_frames(1), .read_client = false});
  ASSERT_TRUE(server);
  LeapWsOptions options = retrying_fast(server->url());
  options.idle_timeout_s = 0.3;
  auto client = connect(options);
  ASSERT_TRUE(client);
  ASSERT_TRUE(eventually([&] { return client->status().counters.disconnects >= 2; }))
      << client->status().reason;
  const LeapWsStatus st = client->status();
  EXPECT_GE(st.counters.connections, 2u);
  EXPECT_EQ(st.reason, "read: timed out");
  std::vector<std::string> out;
  EXPECT_GE(client->poll(out), 1u);
}

TEST(LeapWsClient, ADeadListenerTimesOutTheHandshakeAndTheDestructorReturns) {
  // A socket that listens but never accepts: the TCP connect succeeds through the kernel
  // backlog, the WebSocket handshake never gets an answer.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(fd, 16), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  const std::string url = "ws://127.0.0.1:" + std::to_string(ntohs(addr.sin_port)) + "/v6.json";
  {
    auto client = connect({.url = url, .backoff_initial_s = 0.01, .connect_timeout_s = 0.1});
    ASSERT_TRUE(client);
    ASSERT_TRUE(eventually([&] { return client->status().counters.attempts >= 2; }));
    EXPECT_NE(client->status().reason.find("handshake"), std::string::npos)
        << client->status().reason;
  }
  {
    // Destroyed in the middle of a handshake that would take its full 3 s default timeout.
    auto client = connect({.url = url});
    ASSERT_TRUE(client);
    ASSERT_TRUE(eventually([&] { return client->status().state == LeapWsState::kConnecting; }));
    EXPECT_EQ(client->status().text, "hand tracker: connecting to " + url);
  }
  ::close(fd);
}

TEST(LeapWsClient, DestructorReturnsWhileConnectedToASilentServer) {
  auto server = serve({.script = {}});
  ASSERT_TRUE(server);
  for (int i = 0; i < 5; ++i) {
    auto client = connect({.url = server->url()});
    ASSERT_TRUE(client);
    ASSERT_TRUE(eventually([&] { return client->status().state == LeapWsState::kConnected; }));
  }
  // And while a server streams at full speed.
  auto busy = serve({.script = synthetic_frames(1000), .loop = true});
  ASSERT_TRUE(busy);
  for (int i = 0; i < 5; ++i) {
    auto client = connect({.url = busy->url()});
    ASSERT_TRUE(client);
    ASSERT_TRUE(eventually([&] { return client->status().counters.messages > 100; }));
  }
}

}  // namespace
