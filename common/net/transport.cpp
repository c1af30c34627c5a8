#include "common/net/transport.h"

#include <grpcpp/support/client_interceptor.h>
#include <openssl/crypto.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace reyes {

std::string read_small_file(const std::string& path, size_t max_bytes) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot read");
  std::ostringstream s;
  s << f.rdbuf();
  std::string text = s.str();
  if (text.size() > max_bytes)
    throw std::runtime_error(path + ": larger than " + std::to_string(max_bytes) + " bytes");
  return text;
}

std::vector<std::string> read_token_file(const std::string& path) {
  std::istringstream in(read_small_file(path, 64 << 10));
  std::vector<std::string> tokens;
  std::string line;
  while (std::getline(in, line)) {
    const size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;
    const size_t b = line.find_last_not_of(" \t\r");
    tokens.push_back(line.substr(a, b - a + 1));
  }
  if (tokens.empty()) throw std::runtime_error(path + ": holds no token");
  return tokens;
}

std::string client_token(const std::string& file) {
  if (!file.empty()) return read_token_file(file).front();
  const char* env = std::getenv("REYES_TOKEN");
  return env ? std::string(env) : std::string();
}

namespace {

// Adds the bearer token to the initial metadata of every call on the channel.
class TokenInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit TokenInterceptor(const std::string* header) : header_(header) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA))
      methods->GetSendInitialMetadata()->insert({"authorization", *header_});
    methods->Proceed();
  }

 private:
  const std::string* header_;
};

class TokenInterceptorFactory : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit TokenInterceptorFactory(std::string token) : header_("Bearer " + std::move(token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo*) override {
    return new TokenInterceptor(&header_);
  }

 private:
  std::string header_;
};

}  // namespace

std::shared_ptr<grpc::Channel> make_client_channel(const std::string& address,
                                                   const ClientTransport& t,
                                                   const grpc::ChannelArguments& args) {
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (t.tls()) {
    grpc::SslCredentialsOptions o;
    o.pem_root_certs = read_small_file(t.tls_ca_file);
    if (!t.tls_cert_file.empty()) {
      o.pem_cert_chain = read_small_file(t.tls_cert_file);
      o.pem_private_key = read_small_file(t.tls_key_file);
    }
    creds = grpc::SslCredentials(o);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> chain;
  if (!t.token.empty()) chain.push_back(std::make_unique<TokenInterceptorFactory>(t.token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(address, creds, args,
                                                                 std::move(chain));
}

std::shared_ptr<grpc::ServerCredentials> make_server_credentials(const ServerTransport& t) {
  if (!t.tls()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions o(
      t.tls_client_ca_file.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                   : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  o.pem_key_cert_pairs.push_back(
      {read_small_file(t.tls_key_file), read_small_file(t.tls_cert_file)});
  if (!t.tls_client_ca_file.empty()) o.pem_root_certs = read_small_file(t.tls_client_ca_file);
  return grpc::SslServerCredentials(o);
}

grpc::Status TokenGate::check(const grpc::ServerContext* ctx) const {
  if (tokens_.empty()) return grpc::Status::OK;
  const auto& md = ctx->client_metadata();
  auto it = md.find("authorization");
  if (it == md.end())
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "this coordinator needs a bearer token: pass --token-file FILE or set "
                        "REYES_TOKEN");
  const std::string value(it->second.data(), it->second.size());
  const std::string prefix = "Bearer ";
  if (value.compare(0, prefix.size(), prefix) == 0 && accepts(value.substr(prefix.size())))
    return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                      "the bearer token was not accepted by this coordinator");
}

bool TokenGate::accepts(const std::string& got) const {
  bool ok = false;
  for (const auto& t : tokens_)
    ok |= t.size() == got.size() && CRYPTO_memcmp(t.data(), got.data(), t.size()) == 0;
  return ok;
}

}  // namespace reyes
