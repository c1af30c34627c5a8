#pragma once
// How farm processes reach each other: TLS (server certificates, optionally client
// certificates for mutual TLS) and bearer tokens. Clients attach the token to every call
// through a channel interceptor; the coordinator checks it per service (TokenGate).
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>
#include <vector>

namespace reyes {

struct ClientTransport {
  std::string token;        // sent as "authorization: Bearer <token>"; empty: none
  std::string tls_ca_file;  // PEM roots that sign the coordinator's certificate; empty: no TLS
  std::string tls_cert_file, tls_key_file;  // this client's certificate (mutual TLS)
  bool tls() const { return !tls_ca_file.empty(); }
};

struct ServerTransport {
  std::string tls_cert_file, tls_key_file;  // empty: plaintext
  std::string tls_client_ca_file;           // set: every client must present a certificate
  bool tls() const { return !tls_cert_file.empty(); }
};

// The whole of a small file (a certificate, a key); throws std::runtime_error naming it.
std::string read_small_file(const std::string& path, size_t max_bytes = 1 << 20);
// Tokens, one per line (blank lines and lines starting with '#' skipped); throws when the
// file cannot be read or holds none.
std::vector<std::string> read_token_file(const std::string& path);
// The client token: the first token of `file` when given, else $REYES_TOKEN, else empty.
std::string client_token(const std::string& file);

std::shared_ptr<grpc::Channel> make_client_channel(const std::string& address,
                                                   const ClientTransport& transport,
                                                   const grpc::ChannelArguments& args);
std::shared_ptr<grpc::ServerCredentials> make_server_credentials(const ServerTransport& transport);

// Accepts calls that carry one of its tokens; with no tokens it accepts every call.
class TokenGate {
 public:
  TokenGate() = default;
  explicit TokenGate(std::vector<std::string> tokens) : tokens_(std::move(tokens)) {}
  bool enabled() const { return !tokens_.empty(); }
  // OK, UNAUTHENTICATED (no token sent) or PERMISSION_DENIED (a token not accepted).
  grpc::Status check(const grpc::ServerContext* ctx) const;
  // The same test for a token that came another way (HTTP); constant time per comparison.
  bool accepts(const std::string& token) const;

 private:
  std::vector<std::string> tokens_;
};

}  // namespace reyes
