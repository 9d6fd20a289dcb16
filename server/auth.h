// Who is calling: the one place that turns a call's credential into the
// Caller (app/caller.h) that the handlers and the job service act for.
//
// Credentials, checked in this order:
//  1. a bearer token (metadata "authorization: Bearer <token>") listed in the
//     clients file (docs/FORMATS.md "Clients file"): its client and role;
//  2. with mTLS (--client-ca), the client certificate, which the TLS
//     handshake has already verified against the CA: its common name is the
//     client; a name listed in the clients file gets that entry's role,
//     another name the role client.
// A token that is given but not listed is UNAUTHENTICATED even with a valid
// certificate. Without a clients file and without mTLS nobody is
// authenticated: every caller is AnonymousCaller() (loopback development).
//
// The token itself is never logged and never kept beyond the clients file's
// entries; errors name the client or say what was missing, not the token.
//
// Thread safety: Authenticate is const and may run on any thread.
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "app/caller.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_context.h"
#include "server/server_options.h"

namespace palletplan {

class Authenticator {
 public:
  // Reads the clients file of `options` (if any). Errors: INVALID_ARGUMENT
  // naming the file and the entry (not JSON, unknown key or role, a token
  // shorter than 16 bytes or with whitespace, a token or client twice).
  static absl::StatusOr<Authenticator> Create(const AuthOptions& options);
  Authenticator() = default;

  // The caller of `context`; UNAUTHENTICATED when authentication is on and
  // the call has no valid credential.
  absl::StatusOr<Caller> Authenticate(const grpc::ServerContextBase& context) const;

  // Authentication is on: a clients file or mTLS.
  bool enabled() const { return !entries_.empty() || mtls_; }
  size_t clients() const { return entries_.size(); }

 private:
  struct Entry {
    std::string client;
    Role role = Role::kClient;
    std::string token;  // empty: certificate only
  };
  const Entry* FindToken(std::string_view token) const;
  const Entry* FindClient(std::string_view client) const;

  std::vector<Entry> entries_;
  bool mtls_ = false;
};

// The server credentials of `options`: TLS with the certificate and key
// (and, with client_ca, client certificates required and verified), or
// insecure. Errors: INVALID_ARGUMENT naming the flag (a file that cannot be
// read, only one of cert / key, client CA without TLS); INVALID_ARGUMENT
// for plaintext on an address that is not loopback without --insecure.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const std::string& listen, const AuthOptions& options);

// Whether `listen` (HOST:PORT) is a loopback address (127.0.0.0/8, [::1],
// localhost) or a unix socket.
bool IsLoopback(const std::string& listen);

}  // namespace palletplan
