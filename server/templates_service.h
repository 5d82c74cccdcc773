// graindem.v1.Templates over the callback API: List (paginated in name order) and Get answered
// from the TemplateCatalog; CreateTemplate submits a template job to the job manager (on the
// blocking pool, as SubmitJob: it waits for the disk); DeleteTemplate goes through the job
// manager, which refuses while a queued or running job names the template.
#pragma once

#include "graindem/v1/templates.grpc.pb.h"
#include "server/auth.h"
#include "server/blocking_pool.h"
#include "server/job_manager.h"
#include "server/jobs/template_catalog.h"

namespace graindem::server {

class TemplatesService final : public v1::Templates::CallbackService {
 public:
  TemplatesService(const jobs::TemplateCatalog& catalog, JobManager& manager, const BearerAuth& auth,
                   BlockingPool& pool)
      : catalog_(catalog), manager_(manager), auth_(auth), pool_(pool) {}

  grpc::ServerUnaryReactor* ListTemplates(grpc::CallbackServerContext* context,
                                          const v1::ListTemplatesRequest* request,
                                          v1::ListTemplatesResponse* response) override;
  grpc::ServerUnaryReactor* GetTemplate(grpc::CallbackServerContext* context,
                                        const v1::GetTemplateRequest* request,
                                        v1::ShapeTemplate* response) override;
  grpc::ServerUnaryReactor* CreateTemplate(grpc::CallbackServerContext* context,
                                           const v1::CreateTemplateRequest* request,
                                           v1::Job* response) override;
  grpc::ServerUnaryReactor* DeleteTemplate(grpc::CallbackServerContext* context,
                                           const v1::DeleteTemplateRequest* request,
                                           google::protobuf::Empty* response) override;

 private:
  const jobs::TemplateCatalog& catalog_;
  JobManager& manager_;
  const BearerAuth& auth_;
  BlockingPool& pool_;
};

}  // namespace graindem::server
