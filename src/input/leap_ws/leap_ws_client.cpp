#include "input/leap_ws/leap_ws_client.hpp"

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string_view>
#include <system_error>
#include <thread>

#include "core/names.hpp"
#include "input/leap_ws/io_thread.hpp"
#include "input/leap_ws/message_text.hpp"

namespace flowsculpt::input {
namespace {

using namespace asio_names;  // NOLINT(google-build-using-namespace): beast, websocket, net, tcp

/// Payload bytes asked for per read; a larger message arrives in several reads.
constexpr std::size_t kReadChunk = std::size_t{64} << 10;
/// Event messages larger than this are counted but not parsed.
constexpr std::size_t kMaxEventBytes = std::size_t{64} << 10;

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

/// "2", "0.25", "0.5": a delay the way a person reads it.
std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", s);
  return buf;
}

enum class Drop : std::uint8_t { kNone, kBinary, kOversized };

/// One connection attempt: its stream and read state. Handlers hold it by shared_ptr, so a
/// failed connection lives until its last cancelled operation has completed.
struct Connection {
  explicit Connection(net::io_context& ioc) : ws(ioc), version_timer(ioc) {}
  websocket::stream<beast::tcp_stream> ws;
  net::steady_timer version_timer;
  beast::flat_buffer buffer;
  bool got_version = false;
  bool in_message = false;        ///< part of a message has been read
  Drop drop = Drop::kNone;        ///< why the message being read is discarded
  std::size_t message_bytes = 0;  ///< payload bytes of the message being read
  std::deque<std::string> outbox;
  bool writing = false;
};

}  // namespace

struct LeapWsClient::Impl {
  Impl(LeapWsOptions o, WsUrl u)
      : opt(std::move(o)),
        url(std::move(u)),
        endpoint(net::ip::make_address(url.host), url.port),
        focused(opt.focused) {
    st.text = "hand tracker: connecting to " + url.str();
  }

  LeapWsOptions opt;
  WsUrl url;
  tcp::endpoint endpoint;

  // The I/O thread's state (touched only from handlers on `ioc`). `ioc` comes first so that it
  // is destroyed last, after every I/O object that uses it.
  net::io_context ioc;
  net::executor_work_guard<net::io_context::executor_type> work{ioc.get_executor()};
  net::steady_timer retry_timer{ioc};
  std::shared_ptr<Connection> conn;  ///< the current attempt; null while waiting to retry
  int failures = 0;                  ///< consecutive failed attempts (backoff exponent)
  bool focused;                      ///< sent on every connection
  bool stopping = false;
  std::thread thread;

  // Shared with poll() / status().
  mutable std::mutex mu;
  std::deque<std::string> queue;
  std::size_t queued_bytes = 0;
  LeapWsStatus st;
  int warned_queue_full = 0;  ///< last_warning already says "queue full"

  void run() {
    for (;;) {
      try {
        ioc.run();
        return;
      } catch (const std::exception& e) {
        // A handler threw (std::bad_alloc in a flood, say): drop this connection and retry
        // with backoff, as for any other failure.
        if (stopping) return;
        if (!conn) conn = std::make_shared<Connection>(ioc);
        retry_timer.cancel();
        fail(conn, std::string("internal error: ") + e.what(), LeapWsState::kNotFound, false);
      }
    }
  }

  // --- connection sequence ---------------------------------------------------------------

  void connect() {
    if (stopping) return;
    auto c = std::make_shared<Connection>(ioc);
    conn = c;
    {
      std::lock_guard lock(mu);
      st.state = LeapWsState::kConnecting;
      st.text = "hand tracker: connecting to " + url.str();
      st.retry_in_s = 0.0;
      st.device_streaming.reset();
      ++st.counters.attempts;
    }
    beast::get_lowest_layer(c->ws).expires_after(seconds(opt.connect_timeout_s));
    beast::get_lowest_layer(c->ws).async_connect(
        endpoint, [this, c](beast::error_code ec) { on_connect(c, ec); });
  }

  void on_connect(const std::shared_ptr<Connection>& c, beast::error_code ec) {
    if (c != conn) return;
    if (ec) return fail(c, "connect: " + describe(ec), LeapWsState::kNotFound, false);
    beast::error_code ignored;
    beast::get_lowest_layer(c->ws).socket().set_option(tcp::no_delay(true), ignored);
    beast::get_lowest_layer(c->ws).expires_never();  // the WebSocket timeouts take over
    websocket::stream_base::timeout t{};
    t.handshake_timeout = seconds(opt.connect_timeout_s);
    t.idle_timeout = seconds(opt.idle_timeout_s);
    t.keep_alive_pings = true;
    c->ws.set_option(t);
    c->ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(beast::http::field::user_agent, "flowsculpt");
    }));
    // Messages over the delivery limit are read and discarded piecewise; only a message past
    // this hard cap fails the connection (docs/leap-websocket.md).
    c->ws.read_message_max(std::max<std::size_t>(std::size_t{64} << 20, 4 * opt.max_message_bytes));
    c->ws.async_handshake(url.host_header, url.path,
                          [this, c](beast::error_code e) { on_handshake(c, e); });
  }

  void on_handshake(const std::shared_ptr<Connection>& c, beast::error_code ec) {
    if (c != conn) return;
    if (ec) return fail(c, "handshake: " + describe(ec), LeapWsState::kNotFound, is_protocol(ec));
    c->version_timer.expires_after(seconds(opt.connect_timeout_s));
    c->version_timer.async_wait([this, c](beast::error_code e) {
      if (e || c != conn || c->got_version) return;
      fail(c, "no version message within " + format_seconds(opt.connect_timeout_s) + " s",
           LeapWsState::kNotFound, true);
    });
    read(c);
  }

  void read(const std::shared_ptr<Connection>& c) {
    c->ws.async_read_some(c->buffer, kReadChunk,
                          [this, c](beast::error_code ec, std::size_t n) { on_read(c, ec, n); });
  }

  void on_read(const std::shared_ptr<Connection>& c, beast::error_code ec, std::size_t n) {
    if (c != conn) return;
    if (ec) return fail(c, "read: " + describe(ec), LeapWsState::kNotFound, is_protocol(ec));
    if (!c->in_message) {
      c->in_message = true;
      c->message_bytes = 0;
      c->drop = c->ws.got_binary() ? Drop::kBinary : Drop::kNone;
    }
    c->message_bytes += n;
    if (c->drop == Drop::kNone && c->message_bytes > opt.max_message_bytes)
      c->drop = Drop::kOversized;
    if (c->drop != Drop::kNone) c->buffer.clear();  // read on to the end, keep nothing
    if (c->ws.is_message_done()) {
      c->in_message = false;
      finish_message(c);
      if (c != conn) return;  // the message ended the connection
    }
    read(c);
  }

  void finish_message(const std::shared_ptr<Connection>& c) {
    const std::size_t size = c->message_bytes;
    const Drop drop = c->drop;
    {
      std::lock_guard lock(mu);
      st.counters.bytes += size;
    }
    if (!c->got_version) {
      if (drop != Drop::kNone) {
        c->buffer.clear();
        return fail(c,
                    std::string("the first message is ") +
                        (drop == Drop::kBinary ? "binary" : "oversized") +
                        ", not a version message",
                    LeapWsState::kNotFound, true);
      }
      std::string text = beast::buffers_to_string(c->buffer.data());
      c->buffer.clear();
      return on_version(c, text);
    }
    if (drop != Drop::kNone) {
      std::lock_guard lock(mu);
      if (drop == Drop::kBinary) {
        ++st.counters.dropped_binary;
        st.last_warning = "dropped a binary message of " + std::to_string(size) + " bytes";
      } else {
        ++st.counters.dropped_oversized;
        st.last_warning = "dropped a text message of " + std::to_string(size) + " bytes (limit " +
                          std::to_string(opt.max_message_bytes) + ")";
      }
      warned_queue_full = 0;
      return;
    }
    std::string text = beast::buffers_to_string(c->buffer.data());
    c->buffer.clear();
    switch (classify_message(text)) {
      case MessageClass::kNotObject: {
        std::lock_guard lock(mu);
        ++st.counters.dropped_not_json;
        st.last_warning =
            "dropped a text message that is not a JSON object (" + std::to_string(size) + " bytes)";
        warned_queue_full = 0;
        return;
      }
      case MessageClass::kEvent:
        return on_event(text);
      case MessageClass::kObject:
        return deliver(std::move(text));
    }
  }

  void on_version(const std::shared_ptr<Connection>& c, const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || !j.contains("version") ||
        !j["version"].is_number_integer()) {
      return fail(c, "the first message is not a version message {\"version\": 6, ...}",
                  LeapWsState::kNotFound, true);
    }
    const auto v = j["version"].get<std::int64_t>();
    const int version = static_cast<int>(std::clamp<std::int64_t>(v, -1000000, 1000000));
    std::string service;
    if (j.contains("serviceVersion") && j["serviceVersion"].is_string()) {
      service = sanitize(j["serviceVersion"].get<std::string>(), 64);
    }
    {
      std::lock_guard lock(mu);
      st.protocol_version = version;
      st.service_version = service;
    }
    if (version != 6) {
      return fail(c, "the service speaks protocol version " + std::to_string(version) + ", not 6",
                  LeapWsState::kUnsupported, false);
    }
    c->got_version = true;
    c->version_timer.cancel();
    failures = 0;
    {
      std::lock_guard lock(mu);
      st.state = LeapWsState::kConnected;
      st.retry_in_s = 0.0;
      ++st.counters.connections;
      st.text = connected_text();
    }
    send(c, std::string("{\"background\": ") + (opt.background ? "true" : "false") + "}");
    send(c, std::string("{\"focused\": ") + (focused ? "true" : "false") + "}");
    send(c, std::string("{\"enableGestures\": ") + (opt.enable_gestures ? "true" : "false") + "}");
  }

  void on_event(const std::string& text) {
    std::optional<bool> streaming;
    if (text.size() <= kMaxEventBytes) {
      const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (!j.is_discarded() && j.is_object()) {
        const auto e = j.find("event");
        if (e != j.end() && e->is_object()) {
          const auto type = e->find("type");
          const auto state = e->find("state");
          if (type != e->end() && type->is_string() && *type == "deviceEvent" &&
              state != e->end() && state->is_object()) {
            const auto s = state->find("streaming");
            if (s != state->end() && s->is_boolean()) streaming = s->get<bool>();
          }
        }
      }
    }
    std::lock_guard lock(mu);
    ++st.counters.events;
    if (streaming) {
      st.device_streaming = streaming;
      if (st.state == LeapWsState::kConnected) st.text = connected_text();
    }
  }

  void deliver(std::string text) {
    std::lock_guard lock(mu);
    queued_bytes += text.size();
    queue.push_back(std::move(text));
    ++st.counters.messages;
    while (queue.size() > opt.queue_capacity || queued_bytes > opt.queue_max_bytes) {
      queued_bytes -= queue.front().size();
      queue.pop_front();
      ++st.counters.dropped_queue_full;
      if (!warned_queue_full) {
        warned_queue_full = 1;
        st.last_warning = "dropped the oldest frames: poll() fell behind (queue of " +
                          std::to_string(opt.queue_capacity) + " messages full)";
      }
    }
  }

  // --- sending ----------------------------------------------------------------------------

  void send(const std::shared_ptr<Connection>& c, std::string text) {
    c->outbox.push_back(std::move(text));
    if (!c->writing) write_next(c);
  }

  void write_next(const std::shared_ptr<Connection>& c) {
    c->writing = true;
    c->ws.text(true);
    c->ws.async_write(net::buffer(c->outbox.front()), [this, c](beast::error_code ec, std::size_t) {
      if (c != conn) return;
      if (ec) {
        return fail(c, "write: " + describe(ec), LeapWsState::kNotFound, is_protocol(ec));
      }
      c->outbox.pop_front();
      c->writing = false;
      if (!c->outbox.empty()) write_next(c);
    });
  }

  // --- failure and retry ------------------------------------------------------------------

  void fail(const std::shared_ptr<Connection>& c, const std::string& reason, LeapWsState state,
            bool protocol_error) {
    if (c != conn) return;
    conn.reset();
    beast::get_lowest_layer(c->ws).close();  // completes its pending operations, aborted
    c->version_timer.cancel();
    const double delay = std::min(opt.backoff_max_s,
                                  opt.backoff_initial_s * std::ldexp(1.0, std::min(failures, 30)));
    ++failures;
    {
      std::lock_guard lock(mu);
      if (c->got_version) ++st.counters.disconnects;
      if (protocol_error) ++st.counters.protocol_errors;
      st.state = state;
      st.reason = reason;
      st.retry_in_s = delay;
      st.device_streaming.reset();
      const std::string retry = " (retrying in " + format_seconds(delay) + " s)";
      st.text = state == LeapWsState::kUnsupported ? "hand tracker: unsupported protocol version " +
                                                         std::to_string(st.protocol_version) + retry
                                                   : "hand tracker: not found" + retry;
    }
    if (stopping) return;
    retry_timer.expires_after(seconds(delay));
    retry_timer.async_wait([this](beast::error_code ec) {
      if (!ec && !stopping) connect();
    });
  }

  void shutdown() {
    stopping = true;
    retry_timer.cancel();
    if (conn) {
      beast::get_lowest_layer(conn->ws).close();
      conn->version_timer.cancel();
      conn.reset();
    }
    work.reset();
    ioc.stop();  // pending handlers are destroyed with the io_context, not run
  }

  // --- helpers ----------------------------------------------------------------------------

  std::string connected_text() const {  // mu held
    if (st.device_streaming == false) return "hand tracker: connected, no device streaming";
    if (st.service_version.empty()) return "hand tracker: connected";
    return "hand tracker: connected (service " + st.service_version + ")";
  }

  static bool is_protocol(const beast::error_code& ec) {
    return ec == websocket::condition::protocol_violation ||
           ec == websocket::condition::handshake_failed;
  }

  static std::string describe(const beast::error_code& ec) {
    if (ec == net::error::connection_refused) return "connection refused";
    if (ec == beast::error::timeout) return "timed out";
    if (ec == net::error::eof || ec == websocket::error::closed ||
        ec == net::error::connection_reset) {
      return "connection closed by the service";
    }
    return ec.message();
  }

  static std::string sanitize(std::string s, std::size_t max) {
    if (s.size() > max) s.resize(max);
    for (char& ch : s) {
      const auto u = static_cast<unsigned char>(ch);
      if (u < 0x20 || u == 0x7f) ch = '?';
    }
    return s;
  }
};

namespace {

core::Status check_options(const LeapWsOptions& o) {
  auto bad = [](const std::string& what) { return core::Error{"hand tracker option " + what}; };
  if (o.max_message_bytes < 1024 || o.max_message_bytes > (std::size_t{64} << 20)) {
    return bad("max_message_bytes " + std::to_string(o.max_message_bytes) +
               " out of range 1024..67108864");
  }
  if (o.queue_capacity < 1 || o.queue_capacity > 65536) {
    return bad("queue_capacity " + std::to_string(o.queue_capacity) + " out of range 1..65536");
  }
  if (o.queue_max_bytes < o.max_message_bytes) {
    return bad("queue_max_bytes " + std::to_string(o.queue_max_bytes) +
               " is less than max_message_bytes " + std::to_string(o.max_message_bytes));
  }
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(o.backoff_initial_s, 0.001, 60.0)) {
    return bad("backoff_initial_s " + format_seconds(o.backoff_initial_s) +
               " out of range 0.001..60");
  }
  if (!in(o.backoff_max_s, o.backoff_initial_s, 600.0)) {
    return bad("backoff_max_s " + format_seconds(o.backoff_max_s) +
               " out of range backoff_initial_s..600");
  }
  if (!in(o.connect_timeout_s, 0.05, 60.0)) {
    return bad("connect_timeout_s " + format_seconds(o.connect_timeout_s) +
               " out of range 0.05..60");
  }
  if (!in(o.idle_timeout_s, 0.1, 3600.0)) {
    return bad("idle_timeout_s " + format_seconds(o.idle_timeout_s) + " out of range 0.1..3600");
  }
  return {};
}

}  // namespace

core::Result<std::unique_ptr<LeapWsClient>> LeapWsClient::start(LeapWsOptions options) {
  auto url = parse_ws_url(options.url);
  if (!url) return url.error();
  if (auto ok = check_options(options); !ok) return ok.error();
  auto impl = std::make_unique<Impl>(std::move(options), std::move(url).value());
  Impl* p = impl.get();
  net::post(p->ioc, [p] { p->connect(); });
  if (auto st = start_io_thread_of(*impl, [](Impl& i) { i.run(); }, "hand tracker"); !st) {
    return st.error();
  }
  return std::unique_ptr<LeapWsClient>(new LeapWsClient(std::move(impl)));
}

LeapWsClient::LeapWsClient(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

LeapWsClient::~LeapWsClient() {
  stop_owner(*impl_, [](Impl& i) { i.shutdown(); });
}

std::size_t LeapWsClient::poll(std::vector<std::string>& out) {
  out.clear();
  std::lock_guard lock(impl_->mu);
  out.reserve(impl_->queue.size());
  for (auto& m : impl_->queue) out.push_back(std::move(m));
  impl_->queue.clear();
  impl_->queued_bytes = 0;
  impl_->warned_queue_full = 0;
  return out.size();
}

LeapWsStatus LeapWsClient::status() const {
  std::lock_guard lock(impl_->mu);
  return impl_->st;
}

const WsUrl& LeapWsClient::url() const { return impl_->url; }

void LeapWsClient::set_focused(bool value) {
  Impl* p = impl_.get();
  net::post(p->ioc, [p, value] {
    p->focused = value;
    if (p->conn && p->conn->got_version) {
      p->send(p->conn, std::string("{\"focused\": ") + (value ? "true" : "false") + "}");
    }
  });
}

std::string_view to_string(LeapWsState state) {
  using enum LeapWsState;
  static constexpr core::Named<LeapWsState> kNames[] = {{kConnecting, "connecting"},
                                                        {kConnected, "connected"},
                                                        {kNotFound, "not found"},
                                                        {kUnsupported, "unsupported protocol"}};
  static_assert(core::names_every_value(kNames, kUnsupported));
  return core::name_of(kNames, state);
}

}  // namespace flowsculpt::input
