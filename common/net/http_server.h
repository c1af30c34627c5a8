#pragma once
// A small HTTP server on its own thread (cpp-httplib) for /metrics and the web monitor:
// GET routes only, bound to one address, stopped by stop() or the destructor.
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace reyes {

struct HttpRequest {
  std::string path;
  std::map<std::string, std::string> params;  // query parameters
  std::string authorization;                  // the Authorization header, if any
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
};

class HttpServer {
 public:
  using Handler = std::function<HttpResponse(const HttpRequest&)>;
  HttpServer();
  ~HttpServer();
  void route(const std::string& path, Handler handler);  // before start()
  // Binds host:port (port 0 picks one) and serves on a thread; false with a message.
  bool start(const std::string& address, std::string* error);
  int port() const { return port_; }
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

class TokenGate;
// `handler` behind a token check: with tokens in `gate`, a request must carry one as
// "Authorization: Bearer T" (a Prometheus scrape) or "?token=T" (a browser); else 401.
HttpServer::Handler with_token(const TokenGate* gate, HttpServer::Handler handler);

}  // namespace reyes
