// graindem.v1.Jobs over the gRPC callback API. Unary calls answer from the job manager's
// in-memory table; SubmitJob and CancelJob, which wait for a disk sync, run on a small
// blocking pool so the reactor threads never wait on the disk. WatchJob and ReadResult are
// write reactors that drive themselves from OnWriteDone.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <memory>

#include "graindem/v1/jobs.grpc.pb.h"
#include "server/auth.h"
#include "server/blocking_pool.h"
#include "server/job_manager.h"

namespace graindem::server {

class JobsService final : public v1::Jobs::CallbackService {
 public:
  JobsService(JobManager& manager, const BearerAuth& auth, BlockingPool& pool,
              std::int64_t read_chunk_bytes);

  grpc::ServerUnaryReactor* SubmitJob(grpc::CallbackServerContext* context,
                                      const v1::SubmitJobRequest* request,
                                      v1::Job* response) override;
  grpc::ServerUnaryReactor* GetJob(grpc::CallbackServerContext* context,
                                   const v1::GetJobRequest* request, v1::Job* response) override;
  grpc::ServerUnaryReactor* ListJobs(grpc::CallbackServerContext* context,
                                     const v1::ListJobsRequest* request,
                                     v1::ListJobsResponse* response) override;
  grpc::ServerUnaryReactor* CancelJob(grpc::CallbackServerContext* context,
                                      const v1::CancelJobRequest* request,
                                      v1::Job* response) override;
  grpc::ServerWriteReactor<v1::JobUpdate>* WatchJob(grpc::CallbackServerContext* context,
                                                    const v1::WatchJobRequest* request) override;
  grpc::ServerWriteReactor<v1::ReadResultResponse>* ReadResult(
      grpc::CallbackServerContext* context, const v1::ReadResultRequest* request) override;

 private:
  JobManager& manager_;
  const BearerAuth& auth_;
  BlockingPool& pool_;
  std::int64_t read_chunk_bytes_;
};

}  // namespace graindem::server
