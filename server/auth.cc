#include "server/auth.h"

#include "server/store/atomic_file.h"

namespace graindem::server {

StatusOr<BearerAuth> BearerAuth::FromFile(const std::string& path) {
  StatusOr<std::string> text = store::ReadWholeFile(path);
  if (!text.ok()) return InvalidArgument("--token-file: cannot read '" + path + "'");
  std::string t = text.value();
  const auto first = t.find_first_not_of(" \t\r\n");
  const auto last = t.find_last_not_of(" \t\r\n");
  if (first == std::string::npos) return InvalidArgument("--token-file: '" + path + "' is empty");
  return BearerAuth(t.substr(first, last - first + 1));
}

grpc::Status BearerAuth::Check(const grpc::CallbackServerContext* context) const {
  if (token_.empty()) return grpc::Status::OK;
  const auto& md = context->client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end()) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "authorization: this server needs 'authorization: Bearer <token>' metadata "
            "(graindem --token or GRAINDEM_TOKEN)"};
  }
  const std::string given(it->second.data(), it->second.size());
  const std::string expected = "Bearer " + token_;
  // Constant-time over the expected length, so timing does not reveal a matching prefix.
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (size_t k = 0; k < expected.size(); ++k) {
    const char g = k < given.size() ? given[k] : '\0';
    diff |= static_cast<unsigned char>(g ^ expected[k]);
  }
  if (diff != 0) return {grpc::StatusCode::UNAUTHENTICATED, "authorization: invalid token"};
  return grpc::Status::OK;
}

}  // namespace graindem::server
