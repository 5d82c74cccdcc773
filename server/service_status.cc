#include "server/service_status.h"

namespace graindem::server {

grpc::Status ToGrpcStatus(const Status& status) { return ToGrpcStatus(status, ""); }

grpc::Status ToGrpcStatus(const Status& status, const std::string& field_prefix) {
  if (status.ok()) return grpc::Status::OK;
  // The engine's codes are gRPC's numbers (engine/core/status.h).
  const auto code = static_cast<grpc::StatusCode>(static_cast<int>(status.code()));
  return {code, field_prefix + status.message()};
}

v1::ErrorStatus ToErrorStatus(const grpc::Status& status) {
  v1::ErrorStatus e;
  e.set_code(static_cast<int>(status.error_code()));
  e.set_message(status.error_message());
  return e;
}

}  // namespace graindem::server
