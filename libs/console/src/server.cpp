#include "intentguide/console/server.hpp"

#include <arpa/inet.h>
#include <civetweb.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

namespace intentguide::console {
namespace {

using Clock = std::chrono::steady_clock;
double nowS() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

struct Client {
  std::mutex write;    // held for each write; civetweb frees the connection after close
  bool closed{false};  // set under `write` by the close handler
  mg_connection* conn{nullptr};
  int id{0};
  RateLimit limit{300, 300};
  long errors{0};
  double last_input{0.0};
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

struct ConsoleServer::Impl {
  ServerOptions o;
  ConsoleEngine& engine;
  std::function<void(const std::string&)> log;
  mg_context* ctx{nullptr};
  mutable std::mutex mutex;  // clients, controller
  std::vector<std::shared_ptr<Client>> clients;
  int controller{-1}, next_id{1};
  std::atomic<bool> stop{false};
  std::thread broadcaster;
  robot::Ur5Kinematics kinematics;

  Impl(ServerOptions opt, ConsoleEngine& e, std::function<void(const std::string&)> l)
      : o(std::move(opt)), engine(e), log(std::move(l)) {}

  static void send(Client& c, const std::string& text) {
    const std::lock_guard<std::mutex> lock(c.write);
    if (!c.closed) (void)mg_websocket_write(c.conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
  }
  void error(Client& c, const std::string& why) {
    send(c, nlohmann::json{{"type", "error"}, {"message", why}}.dump());
    if (++c.errors <= 10 || c.errors % 100 == 0)
      log(fmt::format("client {}: refused a message ({}), {} so far", c.id, why, c.errors));
  }
  void welcome(Client& c) {
    send(c, nlohmann::json{{"type", "welcome"}, {"id", c.id}, {"controller", controller}, {"scene", engine.sceneName()}}.dump());
  }
  void releaseControl(int id, const char* why) {  // with the mutex held
    if (controller != id) return;
    controller = -1;
    engine.releaseInput();
    log(fmt::format("client {} released control ({})", id, why));
  }

  void onData(Client& c, int bits, const char* data, std::size_t len) {
    const int opcode = bits & 0xf;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT) {
      if (opcode == MG_WEBSOCKET_OPCODE_BINARY) error(c, "binary frames are not accepted");
      return;
    }
    const std::lock_guard<std::mutex> lock(mutex);
    if (!c.limit.allow(nowS())) {
      error(c, fmt::format("rate limit: at most {:.0f} messages per second", o.rate_limit));
      return;
    }
    const Parsed p = parseClientMessage(std::string_view(data, len));
    if (!p.message) {
      error(c, p.error);
      return;
    }
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, InputMsg>) {
            if (controller != c.id) return error(c, "you are watching: request control first");
            if (m.clutch) c.last_input = nowS();  // idle = no clutch press for idle_timeout
            engine.setInput(m);
          } else if constexpr (std::is_same_v<M, ControlMsg>) {
            if (m.request) {
              if (controller >= 0 && controller != c.id) return error(c, fmt::format("client {} has control", controller));
              controller = c.id;
              c.last_input = nowS();
              log(fmt::format("client {} has control", c.id));
            } else {
              releaseControl(c.id, "on request");
            }
          } else if constexpr (std::is_same_v<M, SettingsMsg>) {
            if (controller != c.id) return error(c, "you are watching: request control first");
            engine.setSettings(m);
          } else if constexpr (std::is_same_v<M, TaskMsg>) {
            if (controller != c.id) return error(c, "you are watching: request control first");
            engine.setTask(m);
          } else {
            if (controller != c.id) return error(c, "you are watching: request control first");
            engine.reset();
          }
        },
        *p.message);
  }

  std::string stateJson(const ConsoleState& s) const {
    nlohmann::json objects = nlohmann::json::array(), probs = nlohmann::json::array(), links = nlohmann::json::array();
    for (int k = 0; k < s.count; ++k) {
      objects.push_back(vec(s.objects[k]));
      probs.push_back(s.probabilities[k]);
    }
    for (const auto& cap : robot::ur5LinkCapsules(kinematics, s.q, 0.0))
      links.push_back({cap.a.x(), cap.a.y(), cap.a.z(), cap.b.x(), cap.b.y(), cap.b.z(), cap.radius});
    const auto& q = s.ee.orientation;
    return nlohmann::json{{"type", "state"},
                          {"t", s.t},
                          {"objects", objects},
                          {"p", probs},
                          {"goal", s.goal},
                          {"prompted", s.prompted},
                          {"force", vec(s.force_world)},
                          {"force_n", s.force_device.norm()},
                          {"ee", vec(s.ee.position)},
                          {"ee_q", {q.x(), q.y(), q.z(), q.w()}},
                          {"pointer", vec(s.pointer)},
                          {"links", links},
                          {"clutch", s.clutch},
                          {"guidance", s.guidance},
                          {"gain", s.gain},
                          {"fault", runtime::toString(s.fault)},
                          {"seq", s.seq},
                          {"trial_time", s.trial_time},
                          {"contact_time", s.contact_time},
                          {"loop", {{"rate_hz", s.loop_rate}, {"late_max_us", s.late_max_us}, {"overruns", s.overruns}}},
                          {"input_timeouts", s.input_timeouts},
                          {"recorded", s.recorded},
                          {"replay", s.replay},
                          {"replay_duration", s.replay_duration},
                          {"controller", controller}}
        .dump();
  }

  // State at push_rate, and at once when the loop has applied a new input (the page's round
  // trip is then the loop's period plus the network, not the push period).
  void broadcast() {
    ConsoleState s;
    bool pending = false;
    long long sent_seq = -2;
    const double period = 1.0 / o.push_rate;
    double last_push = 0.0;
    int timeouts_logged = 0;
    while (!stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      pending = engine.latest(s) || pending;
      if (s.input_timeouts > timeouts_logged) {
        timeouts_logged = s.input_timeouts;
        log(fmt::format("no input from the controlling page for {:.2f} s: the clutch is released ({} so far)",
                        engine.options().input_timeout, timeouts_logged));
      }
      const auto recorded = engine.takeRecorded();
      const double now = nowS();
      const bool due = pending && (s.seq != sent_seq || now - last_push >= period);
      std::vector<std::shared_ptr<Client>> to;
      std::string text;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (controller >= 0) {
          const auto it = std::find_if(clients.begin(), clients.end(), [&](const auto& c) { return c->id == controller; });
          if (it != clients.end() && now - (*it)->last_input > o.idle_timeout) releaseControl(controller, "idle");
        }
        to = clients;
        if (due && !to.empty()) text = stateJson(s);
      }
      if (due) {
        pending = false;
        sent_seq = s.seq;
        last_push = now;
      }
      for (const auto& c : to) {  // not under `mutex`: a slow client never holds up the others' messages
        if (!text.empty()) send(*c, text);
        for (const auto& f : recorded) send(*c, nlohmann::json{{"type", "recorded"}, {"file", f}}.dump());
      }
    }
  }
};

namespace {

// civetweb does not listen on port 0: a free port from the kernel (then released for it).
int freePort(const std::string& address) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  if (fd >= 0) ::close(fd);
  if (port == 0) throw std::runtime_error("no free port on " + address);
  return port;
}

ConsoleServer::Impl* self(void* cbdata) { return static_cast<ConsoleServer::Impl*>(cbdata); }

int onConnect(const mg_connection* conn, void* cbdata) {
  auto* s = self(cbdata);
  if (s->o.token.empty()) return 0;
  const mg_request_info* ri = mg_get_request_info(conn);
  char token[128] = {};
  const char* q = ri && ri->query_string ? ri->query_string : "";
  if (mg_get_var(q, std::strlen(q), "token", token, sizeof token) > 0 && s->o.token == token) return 0;
  s->log(fmt::format("refused a WebSocket from {}: missing or wrong token", ri ? ri->remote_addr : "?"));
  return 1;
}

void onReady(mg_connection* conn, void* cbdata) {
  auto* s = self(cbdata);
  auto c = std::make_shared<Client>();
  c->conn = conn;
  c->limit = RateLimit(s->o.rate_limit, s->o.rate_limit);
  const std::lock_guard<std::mutex> lock(s->mutex);
  c->id = s->next_id++;
  if (s->controller < 0) {
    s->controller = c->id;
    c->last_input = nowS();
  }
  mg_set_user_connection_data(conn, c.get());
  s->clients.push_back(c);
  s->welcome(*c);
  s->log(fmt::format("client {} connected ({}), {} client(s)", c->id, s->controller == c->id ? "control" : "watching",
                     s->clients.size()));
}

int onData(mg_connection* conn, int bits, char* data, size_t len, void* cbdata) {
  auto* c = static_cast<Client*>(mg_get_user_connection_data(conn));
  if (c && (bits & 0xf) != MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) self(cbdata)->onData(*c, bits, data, len);
  return (bits & 0xf) == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE ? 0 : 1;
}

void onClose(const mg_connection* conn, void* cbdata) {
  auto* s = self(cbdata);
  auto* c = static_cast<Client*>(mg_get_user_connection_data(conn));
  if (!c) return;
  {
    const std::lock_guard<std::mutex> lock(c->write);
    c->closed = true;
  }
  const std::lock_guard<std::mutex> lock(s->mutex);
  s->releaseControl(c->id, "disconnected");
  s->log(fmt::format("client {} disconnected", c->id));
  s->clients.erase(std::remove_if(s->clients.begin(), s->clients.end(), [&](const auto& x) { return x.get() == c; }),
                   s->clients.end());
}

}  // namespace

ConsoleServer::ConsoleServer(ServerOptions options, ConsoleEngine& engine, std::function<void(const std::string&)> log)
    : impl_(std::make_unique<Impl>(std::move(options), engine, std::move(log))) {
  auto& o = impl_->o;
  if (o.bind != "127.0.0.1" && o.bind != "localhost" && o.token.empty())
    throw std::invalid_argument("binding " + o.bind + " needs a token");
  mg_init_library(0);
  const std::string address = o.bind == "localhost" ? "127.0.0.1" : o.bind;
  if (o.port == 0) o.port = freePort(address);
  const std::string ports = fmt::format("{}:{}", address, o.port);
  const char* opts[] = {"listening_ports",
                        ports.c_str(),
                        "document_root",
                        o.web_root.c_str(),
                        "num_threads",
                        "8",
                        "enable_directory_listing",
                        "no",
                        "websocket_timeout_ms",
                        "3600000",
                        "tcp_nodelay",
                        "1",
                        nullptr};  // tcp_nodelay: small state frames go out at once (no Nagle delay)
  mg_callbacks callbacks{};
  callbacks.log_message = [](const mg_connection* conn, const char* message) {
    const mg_context* ctx = mg_get_context(conn);
    auto* s = ctx ? static_cast<ConsoleServer::Impl*>(mg_get_user_data(ctx)) : nullptr;
    if (s)
      s->log(std::string("web server: ") + message);
    else
      std::fprintf(stderr, "console: web server: %s\n", message);
    return 1;
  };
  impl_->ctx = mg_start(&callbacks, impl_.get(), opts);
  if (!impl_->ctx) throw std::runtime_error(fmt::format("cannot listen on {} (in use? try --port)", ports));
  mg_set_websocket_handler(impl_->ctx, "/ws", onConnect, onReady, onData, onClose, impl_.get());
  impl_->broadcaster = std::thread([this] { impl_->broadcast(); });
}

ConsoleServer::~ConsoleServer() {
  impl_->stop = true;
  if (impl_->broadcaster.joinable()) impl_->broadcaster.join();
  if (impl_->ctx) mg_stop(impl_->ctx);
}

int ConsoleServer::port() const {
  mg_server_port ports[4];
  const int n = mg_get_server_ports(impl_->ctx, 4, ports);
  return n > 0 ? ports[0].port : impl_->o.port;
}

int ConsoleServer::clients() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return static_cast<int>(impl_->clients.size());
}

}  // namespace intentguide::console
