#include "input/leap_ws/test_ws_server.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <thread>

#include "input/leap_ws/io_thread.hpp"

namespace flowsculpt::input {
namespace {

using namespace asio_names;  // NOLINT(google-build-using-namespace): beast, websocket, net, tcp

struct Session {
  Session(tcp::socket socket, net::io_context& ioc) : ws(std::move(socket)), timer(ioc) {}
  websocket::stream<beast::tcp_stream> ws;
  net::steady_timer timer;
  beast::flat_buffer buffer;
  std::deque<ServedMessage> outbox;
  bool writing = false;
  bool open = false;  ///< handshake done and not closed
  bool script_started = false;
};

}  // namespace

struct TestWsServer::Impl {
  explicit Impl(TestWsServerOptions o) : opt(std::move(o)) {}

  TestWsServerOptions opt;
  std::uint16_t port = 0;

  net::io_context ioc;  // first: destroyed after every I/O object below
  net::executor_work_guard<net::io_context::executor_type> work{ioc.get_executor()};
  tcp::acceptor acceptor{ioc};
  std::vector<std::shared_ptr<Session>> sessions;  // I/O thread only
  std::thread thread;

  mutable std::mutex mu;
  std::vector<std::string> received;
  std::atomic<int> connections{0};
  std::atomic<int> clients{0};
  std::atomic<std::uint64_t> sent{0};

  /// Runs `fn` on the I/O thread and waits for it.
  template <class F>
  auto call(F fn) {
    std::packaged_task<decltype(fn())()> task(std::move(fn));
    auto done = task.get_future();
    net::post(ioc, [&task] { task(); });
    return done.get();
  }

  core::Status listen() {
    beast::error_code ec;
    const tcp::endpoint ep(net::ip::make_address_v4("127.0.0.1"), port);
    acceptor.open(ep.protocol(), ec);
    if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(ep, ec);
    if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
    if (ec) {
      beast::error_code ignored;
      acceptor.close(ignored);
      return core::Error{"test server: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " +
                         ec.message()};
    }
    port = acceptor.local_endpoint().port();
    accept();
    return {};
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // closed by stop(), or a transient error: stop accepting
      auto s = std::make_shared<Session>(std::move(socket), ioc);
      sessions.push_back(s);
      s->ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      s->ws.read_message_max(std::size_t{64} << 10);
      s->ws.async_accept([this, s](beast::error_code e) { on_accept(s, e); });
      accept();
    });
  }

  void on_accept(const std::shared_ptr<Session>& s, beast::error_code ec) {
    if (ec) return close(s);
    s->open = true;
    ++connections;
    ++clients;
    if (!opt.version_message.empty()) s->outbox.push_back(ServedMessage::text(opt.version_message));
    if (!opt.wait_for_client_message) start_script(s);
    kick(s);
    if (opt.read_client) read(s);
  }

  void start_script(const std::shared_ptr<Session>& s) {
    s->script_started = true;
    s->outbox.insert(s->outbox.end(), opt.script.begin(), opt.script.end());
  }

  void read(const std::shared_ptr<Session>& s) {
    s->ws.async_read(s->buffer, [this, s](beast::error_code ec, std::size_t) {
      if (ec || !s->open) return close(s);
      if (s->ws.got_text()) {
        std::lock_guard lock(mu);
        received.push_back(beast::buffers_to_string(s->buffer.data()));
      }
      s->buffer.clear();
      if (!s->script_started) {
        start_script(s);
        kick(s);
      }
      read(s);
    });
  }

  void kick(const std::shared_ptr<Session>& s) {
    if (!s->writing) write_next(s);
  }

  void write_next(const std::shared_ptr<Session>& s) {
    if (!s->open) return;
    if (s->outbox.empty() && opt.loop && s->script_started && !opt.script.empty()) {
      start_script(s);
    }
    if (s->outbox.empty()) {
      s->writing = false;
      return;
    }
    s->writing = true;
    s->ws.binary(s->outbox.front().binary);
    s->ws.async_write(
        net::buffer(s->outbox.front().payload), [this, s](beast::error_code ec, std::size_t) {
          if (ec || !s->open) return close(s);
          s->outbox.pop_front();
          ++sent;
          if (opt.interval_s > 0.0) {
            s->timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                std::chrono::duration<double>(opt.interval_s)));
            s->timer.async_wait([this, s](beast::error_code e) {
              if (e) return close(s);
              write_next(s);
            });
          } else {
            write_next(s);
          }
        });
  }

  void close(const std::shared_ptr<Session>& s) {
    if (s->open) --clients;
    s->open = false;
    s->timer.cancel();
    beast::get_lowest_layer(s->ws).close();
    std::erase(sessions, s);
  }

  void close_all() {
    auto all = sessions;
    for (auto& s : all) close(s);
  }
};

core::Result<std::unique_ptr<TestWsServer>> TestWsServer::start(TestWsServerOptions options) {
  if (!std::isfinite(options.interval_s) || options.interval_s < 0.0 || options.interval_s > 60.0) {
    return core::Error{"test server: interval_s must be in 0..60"};
  }
  auto impl = std::make_unique<Impl>(std::move(options));
  impl->port = impl->opt.port;
  if (auto ok = impl->listen(); !ok) return ok.error();
  if (auto st = start_io_thread_of(*impl, [](Impl& i) { i.ioc.run(); }, "test server"); !st) {
    return st.error();
  }
  return std::unique_ptr<TestWsServer>(new TestWsServer(std::move(impl)));
}

TestWsServer::TestWsServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

TestWsServer::~TestWsServer() {
  stop_owner(*impl_, [](Impl& i) {
    beast::error_code ignored;
    i.acceptor.close(ignored);
    i.close_all();
    i.work.reset();
    i.ioc.stop();
  });
}

std::uint16_t TestWsServer::port() const { return impl_->port; }

std::string TestWsServer::url() const {
  return "ws://127.0.0.1:" + std::to_string(impl_->port) + "/v6.json";
}

void TestWsServer::stop() {
  Impl* p = impl_.get();
  p->call([p] {
    beast::error_code ignored;
    p->acceptor.close(ignored);
    p->close_all();
    return 0;
  });
}

core::Status TestWsServer::restart() {
  Impl* p = impl_.get();
  return p->call([p]() -> core::Status {
    if (p->acceptor.is_open()) return {};
    return p->listen();
  });
}

void TestWsServer::drop_clients() {
  Impl* p = impl_.get();
  p->call([p] {
    p->close_all();
    return 0;
  });
}

void TestWsServer::send_to_all(ServedMessage message) {
  Impl* p = impl_.get();
  p->call([p, m = std::move(message)] {
    for (auto& s : p->sessions) {
      if (!s->open) continue;
      s->outbox.push_back(m);
      p->kick(s);
    }
    return 0;
  });
}

int TestWsServer::connections() const { return impl_->connections.load(); }
int TestWsServer::clients() const { return impl_->clients.load(); }
std::uint64_t TestWsServer::messages_sent() const { return impl_->sent.load(); }

std::vector<std::string> TestWsServer::received() const {
  std::lock_guard lock(impl_->mu);
  return impl_->received;
}

core::Result<std::vector<ServedMessage>> playback_messages(std::string_view json_text,
                                                           std::string_view name) {
  const std::string where(name);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte, json_text.size());
    const auto before = json_text.substr(0, at);
    const auto line = 1 + std::count(before.begin(), before.end(), '\n');
    const auto nl = before.rfind('\n');
    const auto col = nl == std::string_view::npos ? at : at - nl - 1;
    return core::Error{where + ":" + std::to_string(line) + ":" + std::to_string(col) +
                       ": not valid JSON"};
  }
  if (!doc.is_object()) return core::Error{where + ": the top level is not an object"};
  const auto frames = doc.find("frames");
  if (frames == doc.end() || !frames->is_array()) {
    return core::Error{where + ": no \"frames\" array (not a LeapJS playback recording)"};
  }
  if (frames->empty()) return core::Error{where + ": \"frames\" is empty"};
  std::vector<ServedMessage> out;
  out.reserve(frames->size());
  for (std::size_t i = 0; i < frames->size(); ++i) {
    const auto& f = (*frames)[i];
    if (!f.is_object()) {
      return core::Error{where + ": frames[" + std::to_string(i) +
                         "] is not an object (packed playback formats are not supported)"};
    }
    out.push_back(ServedMessage::text(f.dump()));
  }
  return out;
}

core::Result<std::vector<ServedMessage>> load_playback_messages(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Error{path + ": cannot open"};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return core::Error{path + ": read error"};
  return playback_messages(ss.str(), path);
}

}  // namespace flowsculpt::input
