// graindem.v1.Templates over the callback API: List (paginated by position in the name-sorted
// catalog) and Get, answered from the read-only TemplateCatalog.
#pragma once

#include "graindem/v1/templates.grpc.pb.h"
#include "server/auth.h"
#include "server/template_catalog.h"

namespace graindem::server {

class TemplatesService final : public v1::Templates::CallbackService {
 public:
  TemplatesService(const TemplateCatalog& catalog, const BearerAuth& auth)
      : catalog_(catalog), auth_(auth) {}

  grpc::ServerUnaryReactor* ListTemplates(grpc::CallbackServerContext* context,
                                          const v1::ListTemplatesRequest* request,
                                          v1::ListTemplatesResponse* response) override;
  grpc::ServerUnaryReactor* GetTemplate(grpc::CallbackServerContext* context,
                                        const v1::GetTemplateRequest* request,
                                        v1::ShapeTemplate* response) override;

 private:
  const TemplateCatalog& catalog_;
  const BearerAuth& auth_;
};

}  // namespace graindem::server
