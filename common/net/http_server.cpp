#include "common/net/http_server.h"

#include <httplib.h>

#include <thread>

#include "common/net/transport.h"

namespace reyes {

struct HttpServer::Impl {
  httplib::Server server;
  std::thread thread;
};

HttpServer::HttpServer() : impl_(std::make_unique<Impl>()) {}

HttpServer::~HttpServer() { stop(); }

void HttpServer::route(const std::string& path, Handler handler) {
  impl_->server.Get(path, [handler](const httplib::Request& req, httplib::Response& res) {
    HttpRequest r;
    r.path = req.path;
    for (const auto& [k, v] : req.params) r.params[k] = v;
    r.authorization = req.get_header_value("Authorization");
    HttpResponse out = handler(r);
    res.status = out.status;
    res.set_header("Cache-Control", "no-store");
    res.set_content(out.body, out.content_type.c_str());
  });
}

bool HttpServer::start(const std::string& address, std::string* error) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos) {
    *error = "HTTP address \"" + address + "\" is not host:port";
    return false;
  }
  const std::string host = address.substr(0, colon);
  int port = 0;
  try {
    port = std::stoi(address.substr(colon + 1));
  } catch (...) {
    port = -1;
  }
  if (port < 0 || port > 65535) {
    *error = "HTTP address \"" + address + "\" has no valid port";
    return false;
  }
  impl_->server.set_keep_alive_max_count(100);
  impl_->server.set_payload_max_length(1 << 16);  // GET only: requests are small
  if (port == 0) {
    port = impl_->server.bind_to_any_port(host.c_str());
    if (port <= 0) {
      *error = "cannot listen for HTTP on " + address;
      return false;
    }
  } else if (!impl_->server.bind_to_port(host.c_str(), port)) {
    *error = "cannot listen for HTTP on " + address;
    return false;
  }
  port_ = port;
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
  return true;
}

void HttpServer::stop() {
  if (!impl_->thread.joinable()) return;
  impl_->server.stop();
  impl_->thread.join();
}

HttpServer::Handler with_token(const TokenGate* gate, HttpServer::Handler handler) {
  return [gate, handler](const HttpRequest& r) {
    if (gate && gate->enabled()) {
      std::string token;
      if (r.authorization.rfind("Bearer ", 0) == 0) token = r.authorization.substr(7);
      if (auto it = r.params.find("token"); token.empty() && it != r.params.end())
        token = it->second;
      if (!gate->accepts(token))
        return HttpResponse{401, "text/plain; charset=utf-8",
                            "this server needs a bearer token: send \"Authorization: Bearer "
                            "TOKEN\" or add ?token=TOKEN\n"};
    }
    return handler(r);
  };
}

}  // namespace reyes
