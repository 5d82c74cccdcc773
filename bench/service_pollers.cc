// Dashboard pollers against a running job (issue #6, "Benchmark"): a real graindemd on loopback
// runs the same generic scene job (a sphere bed dropped into a box) with no pollers and while
// N dashboard pollers (threads, each with its own channel and stub, as separate dashboards) call
// GetJob and ListJobs alternately at a fixed rate. Reports the latency of each call (p50, p99,
// max in ms), the number of calls, and the engine throughput of each run (ResultInfo and
// Progress) with the drop in %, measured side by side in one process; the order of the two runs
// alternates between repeats so the noise of a shared machine shows. Goal: p99 < 5 ms, drop < 3%.
#include <grpcpp/grpcpp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <google/protobuf/util/json_util.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "tests/e2e/server_process.h"
#include "tests/server/sphere_drop_scene.h"

namespace {

namespace fs = std::filesystem;
namespace v1 = graindem::v1;
using Clock = std::chrono::steady_clock;

struct Options {
  int pollers = 50;
  double rate_hz = 10.0;
  int spheres = 250;
  double duration_s = 1.5;
  int repeat = 2;
  int history_jobs = 20;
  int engine_threads = 1;
  int busy_threads = 0;  // spinning threads in this process during every run (scheduler check)
};

struct Latencies {
  std::vector<double> get_ms, list_ms;
  int failures = 0;
};

struct RunResult {
  bool pollers = false;
  bool ok = false;
  Latencies lat;
  double compute_time_s = 0.0;
  long long steps = 0;
  double progress_steps_per_second = 0.0;  // last value seen while RUNNING
  double wall_s = 0.0;                     // submit to SUCCEEDED, as seen by the client
  // CPU time over the job's run [s]: the whole graindemd process (engine thread + gRPC) and this
  // bench process (the pollers and the bench's own watcher).
  double server_cpu_s = 0.0;
  double bench_cpu_s = 0.0;
};

// utime + stime of a process [s] (/proc/PID/stat fields 14 and 15).
double ProcessCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double ticks = 0.0;
  for (int k = 3; k <= 15 && rest >> field; ++k) {
    if (k >= 14) ticks += std::stod(field);
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double SelfCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

bool IsDone(const v1::Job& j) {
  return j.state() == v1::SUCCEEDED || j.state() == v1::FAILED || j.state() == v1::CANCELLED;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

double Max(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

bool Get(v1::Jobs::Stub& stub, const std::string& name, v1::Job* job) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::GetJobRequest req;
  req.set_name(name);
  return stub.GetJob(&ctx, req, job).ok();
}

bool Submit(v1::Jobs::Stub& stub, const std::string& scene_json, const std::string& display,
            v1::Job* job) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  v1::SubmitJobRequest req;
  req.mutable_spec()->set_display_name(display);
  // As a Scene message: a scene_json of more than 64 KiB fails when the result file's scene_json
  // attribute is written (H5Acreate2), so large beds go as the message.
  google::protobuf::util::JsonParseOptions parse;
  if (!google::protobuf::util::JsonStringToMessage(scene_json, req.mutable_spec()->mutable_scene(),
                                                   parse)
           .ok()) {
    std::fprintf(stderr, "scene JSON does not parse\n");
    return false;
  }
  const grpc::Status s = stub.SubmitJob(&ctx, req, job);
  if (!s.ok()) std::fprintf(stderr, "SubmitJob: %s\n", s.error_message().c_str());
  return s.ok();
}

// Waits (polling every `period`) until `done(job)`; false on an RPC failure or after `limit_s`.
template <class Pred>
bool WaitFor(v1::Jobs::Stub& stub, const std::string& name, Pred done, double limit_s,
             std::chrono::milliseconds period, v1::Job* job,
             const std::function<void(const v1::Job&)>& seen = nullptr) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(limit_s);
  while (Clock::now() < deadline) {
    if (!Get(stub, name, job)) return false;
    if (seen) seen(*job);
    if (done(*job)) return true;
    std::this_thread::sleep_for(period);
  }
  return false;
}

// One dashboard: its own channel and stub; GetJob and ListJobs alternately, on a fixed schedule
// of `rate_hz` calls per second (a late call does not shift the later ones).
void Poller(const std::string& address, const std::string& job, double rate_hz, int index,
            const std::atomic<bool>& stop, Latencies* out) {
  grpc::ChannelArguments args;
  args.SetInt("grpc.use_local_subchannel_pool", 1);  // a connection of its own
  auto stub = v1::Jobs::NewStub(
      grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  // Spread the pollers over one period so they do not all fire at once.
  auto next = Clock::now() + period * index / 64;
  bool get = index % 2 == 0;
  while (!stop.load()) {
    std::this_thread::sleep_until(next);
    if (stop.load()) break;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    const auto t0 = Clock::now();
    bool ok = false;
    if (get) {
      v1::GetJobRequest req;
      req.set_name(job);
      v1::Job j;
      ok = stub->GetJob(&ctx, req, &j).ok();
    } else {
      v1::ListJobsRequest req;
      v1::ListJobsResponse resp;
      ok = stub->ListJobs(&ctx, req, &resp).ok();
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!ok) {
      ++out->failures;
    } else {
      (get ? out->get_ms : out->list_ms).push_back(ms);
    }
    get = !get;
    next += period;
    // Behind by more than a period (overload): skip the missed ticks rather than burst.
    const auto now = Clock::now();
    while (next < now) next += period;
  }
}

RunResult RunOnce(const Options& o, bool with_pollers, const fs::path& dir) {
  RunResult r;
  r.pollers = with_pollers;
  fs::remove_all(dir);
  graindem::testing::ServerProcess server((dir / "data").string(),
                                          {"--engine-threads", std::to_string(o.engine_threads)});
  if (!server.Start()) {
    std::fprintf(stderr, "graindemd did not start:\n%s\n", server.log().c_str());
    return r;
  }
  auto stub = server.Jobs();
  v1::Job job;

  // Earlier jobs in the store, so ListJobs returns a realistic page (they finish in well under
  // a second each).
  graindem::testing::SphereDropOptions tiny;
  tiny.spheres = 8;
  tiny.duration_s = 0.002;
  const std::string tiny_json = graindem::testing::SphereDropSceneJson(tiny);
  for (int h = 0; h < o.history_jobs; ++h) {
    if (!Submit(*stub, tiny_json, "history " + std::to_string(h), &job)) return r;
    if (!WaitFor(*stub, job.name(), IsDone, 60.0, std::chrono::milliseconds(5), &job)) return r;
  }

  graindem::testing::SphereDropOptions bed;
  bed.spheres = o.spheres;
  bed.duration_s = o.duration_s;
  bed.trajectory_interval_s = o.duration_s / 10.0;
  const auto submitted = Clock::now();
  if (!Submit(*stub, graindem::testing::SphereDropSceneJson(bed), "sphere bed", &job)) return r;
  const std::string name = job.name();
  if (!WaitFor(
          *stub, name, [](const v1::Job& j) { return j.state() != v1::QUEUED; }, 60.0,
          std::chrono::milliseconds(5), &job)) {
    return r;
  }

  const double server_cpu0 = ProcessCpuSeconds(server.pid()), bench_cpu0 = SelfCpuSeconds();
  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  std::atomic<unsigned long long> spins{0};
  for (int b = 0; b < o.busy_threads; ++b) {
    busy.emplace_back([&] {
      while (!stop.load(std::memory_order_relaxed)) spins.fetch_add(1, std::memory_order_relaxed);
    });
  }
  std::vector<Latencies> lat(static_cast<size_t>(with_pollers ? o.pollers : 0));
  std::vector<std::thread> threads;
  for (size_t p = 0; p < lat.size(); ++p) {
    threads.emplace_back(Poller, server.address(), name, o.rate_hz, static_cast<int>(p),
                         std::cref(stop), &lat[p]);
  }
  // The bench's own watcher polls at 5 Hz in both runs.
  const bool finished = WaitFor(
      *stub, name, IsDone, 3600.0, std::chrono::milliseconds(200), &job, [&](const v1::Job& j) {
        if (j.state() == v1::RUNNING && j.progress().steps_per_second() > 0.0) {
          r.progress_steps_per_second = j.progress().steps_per_second();
        }
      });
  r.wall_s = std::chrono::duration<double>(Clock::now() - submitted).count();
  r.server_cpu_s = ProcessCpuSeconds(server.pid()) - server_cpu0;
  r.bench_cpu_s = SelfCpuSeconds() - bench_cpu0;
  stop.store(true);
  for (std::thread& t : threads) t.join();
  for (std::thread& t : busy) t.join();
  for (const Latencies& l : lat) {
    r.lat.get_ms.insert(r.lat.get_ms.end(), l.get_ms.begin(), l.get_ms.end());
    r.lat.list_ms.insert(r.lat.list_ms.end(), l.list_ms.begin(), l.list_ms.end());
    r.lat.failures += l.failures;
  }
  if (!finished || job.state() != v1::SUCCEEDED) {
    std::fprintf(stderr, "job %s did not succeed (state %d): %s\n%s\n", name.c_str(),
                 static_cast<int>(job.state()), job.error().message().c_str(),
                 server.log().c_str());
    return r;
  }
  r.compute_time_s = job.result().compute_time_s();
  r.steps = job.result().steps();
  r.ok = true;
  server.Terminate();
  fs::remove_all(dir);
  return r;
}

double StepsPerSecond(const RunResult& r) {
  return r.compute_time_s > 0.0 ? static_cast<double>(r.steps) / r.compute_time_s : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Dashboard pollers against a running graindemd job: RPC latency and engine drop"};
  app.add_option("--pollers", o.pollers, "dashboard pollers (threads, one channel each)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--rate-hz", o.rate_hz, "calls per second of each poller [Hz]")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--spheres", o.spheres, "spheres in the bed")->check(CLI::Range(1, 200000));
  app.add_option("--duration", o.duration_s, "simulated time of the job [s]")
      ->check(CLI::Range(1e-4, 100.0));
  app.add_option("--repeat", o.repeat, "pairs of runs; the order alternates")
      ->check(CLI::Range(1, 100));
  app.add_option("--history-jobs", o.history_jobs, "finished jobs in the store before the run")
      ->check(CLI::Range(0, 1000));
  app.add_option("--engine-threads", o.engine_threads, "graindemd --engine-threads")
      ->check(CLI::Range(1, 1024));
  app.add_option("--busy-threads", o.busy_threads,
                 "threads spinning in this process during every run (a scheduler check)")
      ->check(CLI::Range(0, 64));
  CLI11_PARSE(app, argc, argv);

  const fs::path dir = fs::temp_directory_path() / ("graindem_pollers_" + std::to_string(getpid()));
  std::printf(
      "# %d spheres, %.3g s simulated, %d finished jobs in the store, engine threads %d; "
      "pollers: %d at %.3g Hz each (GetJob and ListJobs alternately)\n",
      o.spheres, o.duration_s, o.history_jobs, o.engine_threads, o.pollers, o.rate_hz);
  std::printf("%-4s %-8s %10s %10s %12s %12s %7s %8s %8s %8s %7s %8s %8s %8s %5s %7s %10s %9s\n",
              "rep", "pollers", "compute_s", "steps", "steps/s", "prog_st/s", "get_n", "get_p50",
              "get_p99", "get_max", "list_n", "list_p50", "list_p99", "list_max", "fail", "wall_s",
              "server_cpu", "bench_cpu");
  std::printf("%-4s %-8s %10s %10s %12s %12s %7s %8s %8s %8s %7s %8s %8s %8s %5s %7s %10s %9s\n",
              "", "", "[s]", "", "[1/s]", "[1/s]", "", "[ms]", "[ms]", "[ms]", "", "[ms]", "[ms]",
              "[ms]", "", "[s]", "[s]", "[s]");
  std::vector<double> drops, drops_progress;
  Latencies all;
  bool ok = true;
  for (int rep = 0; rep < o.repeat; ++rep) {
    RunResult base, loaded;
    for (int k = 0; k < 2; ++k) {
      const bool with = (k == 0) == (rep % 2 == 1);  // rep 0: none first; rep 1: pollers first
      RunResult r = RunOnce(o, with, dir);
      if (!r.ok) {
        std::fprintf(stderr, "run failed\n");
        return 1;
      }
      const Latencies& l = r.lat;
      std::printf(
          "%-4d %-8d %10.3f %10lld %12.1f %12.1f %7zu %8.2f %8.2f %8.2f %7zu %8.2f %8.2f "
          "%8.2f %5d %7.2f %10.2f %9.2f\n",
          rep, with ? o.pollers : 0, r.compute_time_s, r.steps, StepsPerSecond(r),
          r.progress_steps_per_second, l.get_ms.size(), Percentile(l.get_ms, 0.5),
          Percentile(l.get_ms, 0.99), Max(l.get_ms), l.list_ms.size(), Percentile(l.list_ms, 0.5),
          Percentile(l.list_ms, 0.99), Max(l.list_ms), l.failures, r.wall_s, r.server_cpu_s,
          r.bench_cpu_s);
      std::fflush(stdout);
      (with ? loaded : base) = std::move(r);
    }
    drops.push_back(100.0 * (1.0 - StepsPerSecond(loaded) / StepsPerSecond(base)));
    drops_progress.push_back(
        100.0 * (1.0 - loaded.progress_steps_per_second / base.progress_steps_per_second));
    all.get_ms.insert(all.get_ms.end(), loaded.lat.get_ms.begin(), loaded.lat.get_ms.end());
    all.list_ms.insert(all.list_ms.end(), loaded.lat.list_ms.begin(), loaded.lat.list_ms.end());
    all.failures += loaded.lat.failures;
    std::printf(
        "rep %d: throughput drop %.2f %% (ResultInfo steps / compute_time_s), %.2f %% "
        "(Progress.steps_per_second)\n",
        rep, drops.back(), drops_progress.back());
  }
  const double get_p99 = Percentile(all.get_ms, 0.99), list_p99 = Percentile(all.list_ms, 0.99);
  double mean_drop = 0.0;
  for (double d : drops) mean_drop += d / static_cast<double>(drops.size());
  std::printf(
      "all loaded runs: GetJob %zu calls p50 %.2f ms p99 %.2f ms max %.2f ms; ListJobs %zu "
      "calls p50 %.2f ms p99 %.2f ms max %.2f ms; %d failed calls\n",
      all.get_ms.size(), Percentile(all.get_ms, 0.5), get_p99, Max(all.get_ms), all.list_ms.size(),
      Percentile(all.list_ms, 0.5), list_p99, Max(all.list_ms), all.failures);
  ok = get_p99 < 5.0 && list_p99 < 5.0 && mean_drop < 3.0 && all.failures == 0;
  std::printf("goal (p99 < 5 ms, mean drop < 3 %%, no failed call): %s (mean drop %.2f %%)\n",
              ok ? "met" : "NOT met", mean_drop);
  return 0;
}
