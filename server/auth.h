// Optional bearer-token authentication: with a token configured, every Jobs and Templates call
// must carry `authorization: Bearer <token>` metadata, else UNAUTHENTICATED. The comparison
// takes the same time wherever the tokens differ. Health checks stay open (load balancers).
#pragma once

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/server_interceptor.h>

#include <memory>

#include <string>

#include "engine/core/status.h"

namespace graindem::server {

class BearerAuth {
 public:
  BearerAuth() = default;  // no token: every call allowed
  explicit BearerAuth(std::string token) : token_(std::move(token)) {}
  // Reads the token from a file (surrounding white space ignored); an empty file is an error.
  static StatusOr<BearerAuth> FromFile(const std::string& path);

  bool enabled() const { return !token_.empty(); }
  grpc::Status Check(const grpc::CallbackServerContext* context) const;
  // Whether an `authorization` value ("Bearer <token>") carries the token; true when none is
  // configured. Constant-time over the expected length.
  bool Accepts(const std::string& authorization) const;

 private:
  std::string token_;
};

// Server reflection behind the token: with a token configured, a reflection call without it
// gets an error_response (UNAUTHENTICATED) in place of every answer and ends UNAUTHENTICATED,
// so nothing about the services is told. `auth` must outlive the server.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> ReflectionGuard(
    const BearerAuth& auth);

// Whether a listen host (or a Host header's host) is this machine only: 127.0.0.0/8, ::1,
// localhost, or a unix: socket. Brackets around IPv6 addresses are allowed.
bool IsLoopbackHost(const std::string& host);

}  // namespace graindem::server
