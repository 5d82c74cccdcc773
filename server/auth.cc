#include "server/auth.h"

#include <cctype>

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
  if (!Accepts(std::string(it->second.data(), it->second.size()))) {
    return {grpc::StatusCode::UNAUTHENTICATED, "authorization: invalid token"};
  }
  return grpc::Status::OK;
}

bool BearerAuth::Accepts(const std::string& given) const {
  if (token_.empty()) return true;
  const std::string expected = "Bearer " + token_;
  // Constant-time over the expected length, so timing does not reveal a matching prefix.
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (size_t k = 0; k < expected.size(); ++k) {
    const char g = k < given.size() ? given[k] : '\0';
    diff |= static_cast<unsigned char>(g ^ expected[k]);
  }
  return diff == 0;
}

namespace {

constexpr const char* kNeedToken =
    "authorization: server reflection needs 'authorization: Bearer <token>' metadata";

// grpc.reflection.v1alpha.ServerReflectionResponse{error_response (7): ErrorResponse{
// error_code (1) = UNAUTHENTICATED, error_message (2)}}, encoded by hand.
std::string RefusedReflectionAnswer() {
  std::string inner;
  inner.push_back(0x08);
  inner.push_back(static_cast<char>(grpc::StatusCode::UNAUTHENTICATED));
  const std::string m = kNeedToken;
  inner.push_back(0x12);
  inner.push_back(static_cast<char>(m.size()));  // < 128
  inner += m;
  std::string out;
  out.push_back(0x3a);
  out.push_back(static_cast<char>(inner.size()));  // < 128
  return out + inner;
}

class ReflectionInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit ReflectionInterceptor(const BearerAuth& auth) : auth_(auth) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    using grpc::experimental::InterceptionHookPoints;
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_INITIAL_METADATA)) {
      const auto* md = methods->GetRecvInitialMetadata();
      const auto it = md->find("authorization");
      denied_ = it == md->end() || !auth_.Accepts(std::string(it->second.data(), it->second.size()));
    }
    if (denied_ && methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_MESSAGE)) {
      const std::string answer = RefusedReflectionAnswer();
      grpc::Slice slice(answer);
      *methods->GetSerializedSendMessage() = grpc::ByteBuffer(&slice, 1);
    }
    if (denied_ && methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      methods->ModifySendStatus({grpc::StatusCode::UNAUTHENTICATED, kNeedToken});
    }
    methods->Proceed();
  }

 private:
  const BearerAuth& auth_;
  bool denied_ = true;
};

class ReflectionGuardFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit ReflectionGuardFactory(const BearerAuth& auth) : auth_(auth) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    const std::string method = info->method() != nullptr ? info->method() : "";
    if (!auth_.enabled() || method.rfind("/grpc.reflection.", 0) != 0) return nullptr;
    return new ReflectionInterceptor(auth_);
  }

 private:
  const BearerAuth& auth_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> ReflectionGuard(
    const BearerAuth& auth) {
  return std::make_unique<ReflectionGuardFactory>(auth);
}

bool IsLoopbackHost(const std::string& host) {
  if (host.rfind("unix:", 0) == 0) return true;
  std::string h = host;
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  for (char& c : h) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (h == "localhost" || h == "::1" || h == "0:0:0:0:0:0:0:1") return true;
  // 127.0.0.0/8, dotted quad.
  if (h.rfind("127.", 0) != 0) return false;
  int dots = 0;
  for (char c : h) {
    if (c == '.') {
      ++dots;
    } else if (!std::isdigit(static_cast<unsigned char>(c))) {
      return false;
    }
  }
  return dots == 3;
}

}  // namespace graindem::server
