// Errors are values: the engine's Status and the service's own checks become grpc::Status here,
// and only here, so every RPC reports failures the same way.
#pragma once

#include <grpcpp/support/status.h>

#include <string>

#include "engine/core/status.h"
#include "graindem/v1/common.pb.h"

namespace graindem::server {

grpc::Status ToGrpcStatus(const Status& status);
// The same, with the message prefixed by the field path (e.g. "spec.scene.").
grpc::Status ToGrpcStatus(const Status& status, const std::string& field_prefix);
v1::ErrorStatus ToErrorStatus(const grpc::Status& status);

inline grpc::Status InvalidArgumentError(const std::string& m) {
  return {grpc::StatusCode::INVALID_ARGUMENT, m};
}
inline grpc::Status NotFoundError(const std::string& m) { return {grpc::StatusCode::NOT_FOUND, m}; }
inline grpc::Status FailedPreconditionError(const std::string& m) {
  return {grpc::StatusCode::FAILED_PRECONDITION, m};
}
inline grpc::Status ResourceExhaustedError(const std::string& m) {
  return {grpc::StatusCode::RESOURCE_EXHAUSTED, m};
}
inline grpc::Status UnavailableError(const std::string& m) {
  return {grpc::StatusCode::UNAVAILABLE, m};
}
inline grpc::Status InternalError(const std::string& m) { return {grpc::StatusCode::INTERNAL, m}; }

}  // namespace graindem::server
