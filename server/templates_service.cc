#include "server/templates_service.h"

#include <algorithm>

#include "server/page_token.h"
#include "server/service_status.h"

namespace graindem::server {

namespace {

grpc::ServerUnaryReactor* Done(grpc::CallbackServerContext* context, const grpc::Status& s) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(s);
  return reactor;
}

}  // namespace

grpc::ServerUnaryReactor* TemplatesService::ListTemplates(grpc::CallbackServerContext* context,
                                                          const v1::ListTemplatesRequest* request,
                                                          v1::ListTemplatesResponse* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  if (request->page_size() < 0) return Done(context, InvalidArgumentError("page_size: must be >= 0"));
  const int page_size = request->page_size() == 0 ? 50 : std::min(request->page_size(), 1000);
  const auto& all = catalog_.templates();
  auto it = all.begin();
  if (!request->page_token().empty()) {
    PagePosition after;
    if (!DecodePageToken(request->page_token(), &after)) {
      return Done(context, InvalidArgumentError("page_token: not a token returned by ListTemplates"));
    }
    it = std::upper_bound(all.begin(), all.end(), after.name,
                          [](const std::string& n, const v1::ShapeTemplate& t) { return n < t.name(); });
  }
  for (; it != all.end() && response->templates_size() < page_size; ++it) {
    v1::ShapeTemplate* t = response->add_templates();
    *t = *it;
    if (request->view() != v1::TEMPLATE_VIEW_FULL) t->clear_spheres();
  }
  if (it != all.end()) {
    response->set_next_page_token(EncodePageToken({0, response->templates().rbegin()->name()}));
  }
  response->set_total_size(static_cast<int>(all.size()));
  return Done(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* TemplatesService::GetTemplate(grpc::CallbackServerContext* context,
                                                        const v1::GetTemplateRequest* request,
                                                        v1::ShapeTemplate* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  const std::string& name = request->name();
  if (name.rfind("templates/", 0) != 0 || name.size() == 10 || name.size() > 200 ||
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-", 10) != std::string::npos) {
    return Done(context, InvalidArgumentError("name: '" + name +
                                              "' is not a template name; expected templates/{id} "
                                              "with id [a-z0-9-]"));
  }
  const v1::ShapeTemplate* t = catalog_.Find(name);
  if (t == nullptr) return Done(context, NotFoundError("name: no template '" + name + "'"));
  *response = *t;
  if (request->view() == v1::TEMPLATE_VIEW_BASIC) response->clear_spheres();
  return Done(context, grpc::Status::OK);
}

}  // namespace graindem::server
