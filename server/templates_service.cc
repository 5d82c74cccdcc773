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

grpc::Status CheckName(const std::string& name) {
  if (name.rfind("templates/", 0) != 0 || !jobs::IsValidTemplateId(name.substr(10))) {
    return InvalidArgumentError("name: '" + name +
                                "' is not a template name; expected templates/{id} with id "
                                "[a-z0-9-], 1-63 characters starting with a letter");
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::ServerUnaryReactor* TemplatesService::ListTemplates(grpc::CallbackServerContext* context,
                                                          const v1::ListTemplatesRequest* request,
                                                          v1::ListTemplatesResponse* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  if (request->page_size() < 0) return Done(context, InvalidArgumentError("page_size: must be >= 0"));
  const int page_size = request->page_size() == 0 ? 50 : std::min(request->page_size(), 1000);
  PagePosition after;
  if (!request->page_token().empty() && !DecodePageToken(request->page_token(), &after)) {
    return Done(context, InvalidArgumentError("page_token: not a token returned by ListTemplates"));
  }
  bool more = false;
  for (v1::ShapeTemplate& t : catalog_.Page(after.name, page_size,
                                            request->view() == v1::TEMPLATE_VIEW_FULL, &more)) {
    *response->add_templates() = std::move(t);
  }
  if (more && response->templates_size() > 0) {
    response->set_next_page_token(EncodePageToken({0, response->templates().rbegin()->name()}));
  }
  response->set_total_size(catalog_.size());
  return Done(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* TemplatesService::GetTemplate(grpc::CallbackServerContext* context,
                                                        const v1::GetTemplateRequest* request,
                                                        v1::ShapeTemplate* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  if (grpc::Status s = CheckName(request->name()); !s.ok()) return Done(context, s);
  std::optional<v1::ShapeTemplate> t = catalog_.Find(request->name());
  if (!t) return Done(context, NotFoundError("name: no template '" + request->name() + "'"));
  *response = std::move(*t);
  if (request->view() == v1::TEMPLATE_VIEW_BASIC) response->clear_spheres();
  return Done(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* TemplatesService::CreateTemplate(grpc::CallbackServerContext* context,
                                                           const v1::CreateTemplateRequest* request,
                                                           v1::Job* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  pool_.Post([this, request, response, reactor] {
    v1::SubmitJobRequest submit;
    submit.set_request_id(request->request_id());
    submit.set_job_id(request->job_id());
    submit.mutable_spec()->set_display_name(request->display_name());
    *submit.mutable_spec()->mutable_template_build() = request->spec();
    reactor->Finish(manager_.Submit(submit, response));
  });
  return reactor;
}

grpc::ServerUnaryReactor* TemplatesService::DeleteTemplate(grpc::CallbackServerContext* context,
                                                           const v1::DeleteTemplateRequest* request,
                                                           google::protobuf::Empty* /*response*/) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  if (grpc::Status s = CheckName(request->name()); !s.ok()) return Done(context, s);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  pool_.Post([this, request, reactor] { reactor->Finish(manager_.DeleteTemplate(request->name())); });
  return reactor;
}

}  // namespace graindem::server
