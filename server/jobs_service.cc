#include "server/jobs_service.h"

#include <algorithm>
#include <fstream>
#include <mutex>

#include "server/service_status.h"

namespace graindem::server {

namespace {

grpc::ServerUnaryReactor* Done(grpc::CallbackServerContext* context, const grpc::Status& s) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(s);
  return reactor;
}

template <class Message>
class FailedWriter final : public grpc::ServerWriteReactor<Message> {
 public:
  explicit FailedWriter(const grpc::Status& s) { this->Finish(s); }
  void OnDone() override { delete this; }
};

// One WatchJob stream. The manager publishes from engine threads into the shared stream
// state, which holds only the newest update and writes it when the previous write is done, so
// updates conflate per subscriber. The state outlives the reactor (the manager may still hold
// it in a publish loop), and once finished it never touches the reactor again. StartWrite and
// Finish are called outside the mutex; the reactor cannot be destroyed while a write is
// started, because Finish is only ever called with no write in flight.
class WatchReactor;

class WatchStream final : public WatchSink {
 public:
  WatchStream(WatchReactor* reactor, double interval) : WatchSink(interval), reactor_(reactor) {}

  void Publish(const v1::JobUpdate& update) override {
    std::unique_lock lock(mu_);
    if (finished_) return;
    // Keep an undelivered snapshot when the newer update has none.
    const bool keep_chains =
        pending_valid_ && pending_.has_force_chains() && !update.has_force_chains();
    v1::ForceChainSnapshot chains;
    if (keep_chains) chains.Swap(pending_.mutable_force_chains());
    pending_ = update;
    if (keep_chains) pending_.mutable_force_chains()->Swap(&chains);
    pending_valid_ = true;
    if (!writing_) StartNextLocked(lock);
  }

  void WriteDone(bool ok) {
    std::unique_lock lock(mu_);
    writing_ = false;
    if (!ok) return FinishLocked(lock, {grpc::StatusCode::CANCELLED, "stream broken"});
    if (IsTerminal(in_flight_.job().state())) return FinishLocked(lock, grpc::Status::OK);
    if (cancelled_) {
      return FinishLocked(lock, {grpc::StatusCode::CANCELLED, "cancelled by the client"});
    }
    if (pending_valid_) StartNextLocked(lock);
  }

  void Cancel() {
    std::unique_lock lock(mu_);
    cancelled_ = true;
    if (!writing_) FinishLocked(lock, {grpc::StatusCode::CANCELLED, "cancelled by the client"});
  }

  void FinishNow(const grpc::Status& s) {
    std::unique_lock lock(mu_);
    FinishLocked(lock, s);
  }

 private:
  void StartNextLocked(std::unique_lock<std::mutex>& lock);
  void FinishLocked(std::unique_lock<std::mutex>& lock, const grpc::Status& s);

  WatchReactor* reactor_;
  std::mutex mu_;
  v1::JobUpdate pending_, in_flight_;
  bool pending_valid_ = false;
  bool writing_ = false;
  bool cancelled_ = false;
  bool finished_ = false;
};

class WatchReactor final : public grpc::ServerWriteReactor<v1::JobUpdate> {
 public:
  WatchReactor(JobManager& manager, const v1::WatchJobRequest& request)
      : manager_(manager), name_(request.name()) {
    const double interval = request.force_chain_interval_s();
    stream_ = std::make_shared<WatchStream>(this, interval >= 0.0 ? interval : 0.0);
    if (!(interval >= 0.0)) {
      stream_->FinishNow(
          InvalidArgumentError("force_chain_interval_s: must be >= 0 (simulated seconds)"));
      return;
    }
    v1::JobUpdate first;
    grpc::Status s = manager_.Watch(name_, stream_, first.mutable_job());
    if (!s.ok()) {
      stream_->FinishNow(s);
      return;
    }
    registered_ = true;
    stream_->Publish(first);
  }

  void OnWriteDone(bool ok) override { stream_->WriteDone(ok); }
  void OnCancel() override { stream_->Cancel(); }
  void OnDone() override {
    if (registered_) manager_.Unwatch(name_, stream_.get());
    delete this;
  }

 private:
  JobManager& manager_;
  std::string name_;
  std::shared_ptr<WatchStream> stream_;
  bool registered_ = false;
};

void WatchStream::StartNextLocked(std::unique_lock<std::mutex>& lock) {
  in_flight_.Swap(&pending_);
  pending_.Clear();
  pending_valid_ = false;
  writing_ = true;
  lock.unlock();
  reactor_->StartWrite(&in_flight_);
}

void WatchStream::FinishLocked(std::unique_lock<std::mutex>& lock, const grpc::Status& s) {
  if (finished_) return;
  finished_ = true;
  lock.unlock();
  reactor_->Finish(s);
}

// One ReadResult stream: chunks from read_offset up to read_limit, read as each write
// completes (a chunk read from the page cache takes microseconds).
class ReadReactor final : public grpc::ServerWriteReactor<v1::ReadResultResponse> {
 public:
  ReadReactor(JobManager& manager, const v1::ReadResultRequest& request, std::int64_t chunk)
      : chunk_(chunk) {
    std::string path;
    v1::ResultInfo info;
    if (grpc::Status s = manager.Result(request.name(), &path, &info); !s.ok()) {
      Finish(s);
      return;
    }
    total_ = info.size_bytes();
    digest_ = info.sha256_hex();
    if (request.read_offset() < 0 || request.read_offset() > total_) {
      Finish({grpc::StatusCode::OUT_OF_RANGE,
              "read_offset: " + std::to_string(request.read_offset()) +
                  " is outside the result file of " + std::to_string(total_) + " bytes"});
      return;
    }
    if (request.read_limit() < 0) {
      Finish(InvalidArgumentError("read_limit: must be >= 0 (0: to the end)"));
      return;
    }
    offset_ = request.read_offset();
    // Compared with what is left, never summed: offset + a huge limit would overflow.
    end_ = request.read_limit() == 0 || request.read_limit() >= total_ - offset_
               ? total_
               : offset_ + request.read_limit();
    in_.open(path, std::ios::binary);
    if (!in_) {
      Finish(InternalError("result file of " + request.name() + " cannot be opened"));
      return;
    }
    in_.seekg(offset_);
    Next();
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish({grpc::StatusCode::CANCELLED, "stream broken"});
      return;
    }
    Next();
  }
  void OnDone() override { delete this; }

 private:
  void Next() {
    // An empty file or an offset at the end still gets one message with size and digest.
    if (offset_ >= end_ && sent_any_) {
      Finish(grpc::Status::OK);
      return;
    }
    const std::int64_t n = std::min(chunk_, end_ - offset_);
    std::string* data = message_.mutable_data();
    data->resize(static_cast<size_t>(n));
    in_.read(data->data(), n);
    if (in_.gcount() != n) {
      Finish({grpc::StatusCode::DATA_LOSS, "result file shorter than recorded"});
      return;
    }
    message_.set_offset(offset_);
    message_.set_total_size_bytes(total_);
    message_.set_sha256_hex(digest_);
    offset_ += n;
    sent_any_ = true;
    StartWrite(&message_);
  }

  std::int64_t chunk_;
  std::int64_t total_ = 0, offset_ = 0, end_ = 0;
  std::string digest_;
  std::ifstream in_;
  v1::ReadResultResponse message_;
  bool sent_any_ = false;
};

}  // namespace

JobsService::JobsService(JobManager& manager, const BearerAuth& auth, BlockingPool& pool,
                         std::int64_t read_chunk_bytes)
    : manager_(manager), auth_(auth), pool_(pool), read_chunk_bytes_(read_chunk_bytes) {}

grpc::ServerUnaryReactor* JobsService::SubmitJob(grpc::CallbackServerContext* context,
                                                 const v1::SubmitJobRequest* request,
                                                 v1::Job* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  pool_.Post([this, request, response, reactor] {
    reactor->Finish(manager_.Submit(*request, response));
  });
  return reactor;
}

grpc::ServerUnaryReactor* JobsService::GetJob(grpc::CallbackServerContext* context,
                                              const v1::GetJobRequest* request,
                                              v1::Job* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  return Done(context, manager_.Get(request->name(), response));
}

grpc::ServerUnaryReactor* JobsService::ListJobs(grpc::CallbackServerContext* context,
                                                const v1::ListJobsRequest* request,
                                                v1::ListJobsResponse* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  return Done(context, manager_.List(*request, response));
}

grpc::ServerUnaryReactor* JobsService::CancelJob(grpc::CallbackServerContext* context,
                                                 const v1::CancelJobRequest* request,
                                                 v1::Job* response) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return Done(context, s);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  pool_.Post([this, request, response, reactor] {
    reactor->Finish(manager_.Cancel(request->name(), response));
  });
  return reactor;
}

grpc::ServerWriteReactor<v1::JobUpdate>* JobsService::WatchJob(
    grpc::CallbackServerContext* context, const v1::WatchJobRequest* request) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) return new FailedWriter<v1::JobUpdate>(s);
  return new WatchReactor(manager_, *request);
}

grpc::ServerWriteReactor<v1::ReadResultResponse>* JobsService::ReadResult(
    grpc::CallbackServerContext* context, const v1::ReadResultRequest* request) {
  if (grpc::Status s = auth_.Check(context); !s.ok()) {
    return new FailedWriter<v1::ReadResultResponse>(s);
  }
  return new ReadReactor(manager_, *request, read_chunk_bytes_);
}

}  // namespace graindem::server
