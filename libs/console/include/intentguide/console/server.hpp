#pragma once
// The console's web server: the page (static files) and one WebSocket (/ws) on one port, with
// civetweb (Debian libcivetweb): its WebSocket writes are locked per connection, so the
// broadcaster thread pushes state while civetweb's own threads read, with no event loop of
// ours. Binds 127.0.0.1 unless told; any other address requires the token printed at start.
#include <functional>
#include <memory>
#include <string>

#include "intentguide/console/engine.hpp"

namespace intentguide::console {

struct ServerOptions {
  std::string bind{"127.0.0.1"};
  int port{8080};             ///< 0: any free port (port() says which)
  std::string web_root;       ///< index.html, app.js, node_modules/three
  std::string token;          ///< required as ?token= when not empty
  double push_rate{60.0};     ///< Hz, state to every client
  double idle_timeout{60.0};  ///< s without input: the controller loses control
  double rate_limit{300.0};   ///< messages per second per client (bursts of the same size)
};

class ConsoleServer {
 public:
  ConsoleServer(ServerOptions options, ConsoleEngine& engine, std::function<void(const std::string&)> log);
  ~ConsoleServer();
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;
  /// The port listened on.
  [[nodiscard]] int port() const;
  [[nodiscard]] int clients() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentguide::console
