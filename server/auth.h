// Optional bearer-token authentication: with a token configured, every Jobs and Templates call
// must carry `authorization: Bearer <token>` metadata, else UNAUTHENTICATED. The comparison
// takes the same time wherever the tokens differ. Health checks stay open (load balancers).
#pragma once

#include <grpcpp/grpcpp.h>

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

 private:
  std::string token_;
};

}  // namespace graindem::server
