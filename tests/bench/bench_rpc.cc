// synergos-bench rpc: the cost of the gRPC layer of synergosd on loopback. Starts the real server
// on a free loopback port, then measures, in this process:
//   - a 64-byte unary baseline call (Scene.GetSceneVersion): latency p50 / p99;
//   - a trivial plan (left arm, elbow +0.05 rad, RRTConnect, one instance; its straight motion is
//     free, so the server answers it without racing): end-to-end latency and its overhead =
//     end-to-end minus the core time the response reports (metrics.planning_time_s), p50 / p99,
//     and the overhead's ratio to the baseline call;
//   - the same plan with try_direct_motion false (RRTConnect searches, ~0.3 ms of core time plus
//     the timing of its longer path): the same figures;
//   - Plan throughput of the Assembly task (thesis Section 4.1, table scene: N_c = 100 task draws
//     solved by IK, RRTConnect, one instance per plan) with 1, 2, 8 and 32 concurrent clients, and
//     each level's ratio to one client.
// Options: --calls N (baseline and trivial plans, default 2000 / 500), --plans N (per throughput
// level, default 64).

#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "synergos/v1/planning.grpc.pb.h"
#include "synergos/v1/scene.grpc.pb.h"
#include "tests/bench/bench.h"
#include "tests/bench/bench_server.h"

namespace {

namespace v1 = synergos::v1;
using Clock = std::chrono::steady_clock;

void Deadline(grpc::ClientContext& ctx, double s) {
  ctx.set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(s)));
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

v1::PlanRequest TrivialPlan(double home_elbow) {
  v1::PlanRequest r;
  r.set_group("left_arm");
  auto* js = r.mutable_goal()->mutable_joint_state();
  js->add_names("left_elbow_joint");
  js->add_positions(home_elbow + 0.05);
  r.set_planner("rrtconnect");
  r.set_model("none");
  r.set_num_instances(1);
  r.set_seed(7);
  r.set_simplify(false);
  return r;
}

// The Assembly task of the thesis (robots/madar/tasks/assembly.json) in the table scene: the server
// draws N_c = 100 start and goal object poses, solves them by IK and races the queries; RRTConnect
// without synergies, one instance, each seed its own draws. Seeds vary per call (seed 0: drawn).
v1::PlanRequest AssemblyPlan() {
  v1::PlanRequest r;
  r.set_group("arms");
  r.mutable_goal()->mutable_task()->set_task("assembly");
  r.set_planner("rrtconnect");
  r.set_model("none");
  r.set_num_instances(1);
  r.set_allowed_time_s(10);
  return r;
}

// Plans `request` `calls` times (after 20 warm-up calls) and prints, under `tag`, the end-to-end
// latency, the overhead (end-to-end minus the core time the response reports) and where it goes,
// from the response header: the scheduler hand-off (queue_time_s), the call's work around the plan
// (server_time_s - planning_time_s: request conversion, result filling, logging) and the rest
// (gRPC in and out, client and server threads waking up). False when no plan succeeded.
bool MeasurePlanOverhead(v1::Planning::Stub& planning, const v1::PlanRequest& request, int calls,
                         double baseline, const std::string& tag) {
  std::vector<double> e2e, overhead, queue, around, transport, core, core_queries, core_timing;
  int failed = 0, direct = 0;
  for (int i = 0; i < calls + 20; ++i) {
    grpc::ClientContext ctx;
    Deadline(ctx, 10);
    v1::PlanResponse out;
    const auto t0 = Clock::now();
    const grpc::Status s = planning.Plan(&ctx, request, &out);
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!s.ok() || out.result().status().code() != v1::Status::SUCCESS) {
      ++failed;
      continue;
    }
    if (i < 20) continue;
    if (out.result().direct_motion()) ++direct;
    const double planning_time = out.result().metrics().planning_time_s();
    e2e.push_back(t);
    core.push_back(planning_time);
    core_queries.push_back(out.result().metrics().query_selection_time_s());
    core_timing.push_back(out.result().metrics().time_parameterisation_s());
    overhead.push_back(t - planning_time);
    queue.push_back(out.header().queue_time_s());
    around.push_back(out.header().server_time_s() - planning_time);
    transport.push_back(t - out.header().queue_time_s() - out.header().server_time_s());
  }
  if (e2e.empty()) {
    std::fprintf(stderr, "rpc: no %s succeeded\n", tag.c_str());
    return false;
  }
  using synergos::bench::Metric;
  Metric(tag + "_e2e_p50", Percentile(e2e, 0.5) * 1e6, "us");
  Metric(tag + "_e2e_p99", Percentile(e2e, 0.99) * 1e6, "us");
  Metric(tag + "_core_p50", Percentile(core, 0.5) * 1e6, "us");
  Metric(tag + "_core_queries_p50", Percentile(core_queries, 0.5) * 1e6, "us");
  Metric(tag + "_core_timing_p50", Percentile(core_timing, 0.5) * 1e6, "us");
  Metric(tag + "_overhead_p50", Percentile(overhead, 0.5) * 1e6, "us");
  Metric(tag + "_overhead_p99", Percentile(overhead, 0.99) * 1e6, "us");
  Metric(tag + "_overhead_over_baseline_p50", Percentile(overhead, 0.5) / baseline, "x");
  Metric(tag + "_failures", failed);
  Metric(tag + "_direct_motion_share", static_cast<double>(direct) / static_cast<double>(e2e.size()));
  Metric(tag + "_queue_p50", Percentile(queue, 0.5) * 1e6, "us");
  Metric(tag + "_around_core_p50", Percentile(around, 0.5) * 1e6, "us");
  Metric(tag + "_transport_p50", Percentile(transport, 0.5) * 1e6, "us");
  return true;
}

int RunRpcBench(const std::vector<std::string>& args) {
  int calls = 2000, plan_calls = 500, plans = 64;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--calls") {
      calls = std::max(10, std::atoi(args[i + 1].c_str()));
      plan_calls = std::max(10, calls / 4);
    }
    if (args[i] == "--plans") plans = std::max(4, std::atoi(args[i + 1].c_str()));
  }
  synergos::bench::SynergosdProcess server({"--queue-limit", "128", "--scene", "table"});
  auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
  auto scene = v1::Scene::NewStub(channel);
  auto planning = v1::Planning::NewStub(channel);
  {  // ready
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    for (;;) {
      grpc::ClientContext ctx;
      Deadline(ctx, 2);
      v1::GetSceneVersionResponse out;
      if (scene->GetSceneVersion(&ctx, v1::GetSceneVersionRequest(), &out).ok()) break;
      if (Clock::now() > deadline) {
        std::fprintf(stderr, "rpc: synergosd never answered\n");
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  // Baseline: a small unary call.
  v1::GetSceneVersionRequest small;
  small.mutable_header()->set_request_id("bench-baseline-0000000000000000000000000000000000000");
  std::printf("baseline request %zu bytes\n", small.ByteSizeLong());
  std::vector<double> base, base_queue, base_transport;
  for (int i = 0; i < calls + 100; ++i) {
    grpc::ClientContext ctx;
    Deadline(ctx, 5);
    v1::GetSceneVersionResponse out;
    const auto t0 = Clock::now();
    if (!scene->GetSceneVersion(&ctx, small, &out).ok()) return 1;
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    if (i < 100) continue;
    base.push_back(t);
    base_queue.push_back(out.header().queue_time_s());
    base_transport.push_back(t - out.header().queue_time_s() - out.header().server_time_s());
  }

  // The trivial plan. The home elbow value: the first plan's start.
  double elbow = 0.0;
  {
    v1::PlanRequest probe = TrivialPlan(0.0);
    probe.mutable_goal()->set_named_state("home");
    grpc::ClientContext ctx;
    Deadline(ctx, 10);
    v1::PlanResponse out;
    if (!planning->Plan(&ctx, probe, &out).ok() || out.result().trajectory().points_size() == 0) return 1;
    elbow = out.result().trajectory().points(0).positions(2);  // left_arm order: pan, lift, elbow, ...
  }
  using synergos::bench::Metric;
  Metric("rpc.baseline_unary_p50", Percentile(base, 0.5) * 1e6, "us");
  Metric("rpc.baseline_unary_p99", Percentile(base, 0.99) * 1e6, "us");
  Metric("rpc.baseline_queue_p50", Percentile(base_queue, 0.5) * 1e6, "us");
  Metric("rpc.baseline_transport_p50", Percentile(base_transport, 0.5) * 1e6, "us");
  // The trivial plan: the straight motion is free, so the server answers it without racing
  // (PlanRequest.try_direct_motion, on by default). The same plan searched by RRTConnect
  // (try_direct_motion false) shows how the overhead grows with the time the call keeps a worker
  // busy: gRPC's and the client's threads sleep meanwhile and must be woken.
  v1::PlanRequest searched = TrivialPlan(elbow);
  searched.set_try_direct_motion(false);
  if (!MeasurePlanOverhead(*planning, TrivialPlan(elbow), plan_calls, Percentile(base, 0.5),
                           "rpc.trivial_plan") ||
      !MeasurePlanOverhead(*planning, searched, plan_calls, Percentile(base, 0.5), "rpc.searched_plan")) {
    return 1;
  }

  // Throughput of the Assembly task plan.
  double one = 0.0;
  for (int clients : {1, 2, 8, 32}) {
    std::atomic<int> next{0}, ok{0}, bad{0};
    const v1::PlanRequest assembly = AssemblyPlan();
    const auto t0 = Clock::now();
    std::vector<std::thread> threads;
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&] {
        auto client = v1::Planning::NewStub(channel);
        while (next.fetch_add(1) < plans) {
          grpc::ClientContext ctx;
          Deadline(ctx, 60);
          v1::PlanResponse out;
          const grpc::Status s = client->Plan(&ctx, assembly, &out);
          (s.ok() && out.result().status().code() == v1::Status::SUCCESS ? ok : bad)++;
        }
      });
    }
    for (auto& t : threads) t.join();
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double rate = ok.load() / seconds;
    if (clients == 1) one = rate;
    const std::string tag = "rpc.assembly_plan_throughput_" + std::to_string(clients) + "_clients";
    Metric(tag, rate, "plans/s");
    Metric(tag + "_ratio_to_1", one > 0 ? rate / one : 0.0, "x");
    Metric(tag + "_failures", bad.load());
  }
  std::printf(
      "planning threads: %u cores; throughput plans race one instance each on the server's shared pool\n",
      std::thread::hardware_concurrency());
  return 0;
}

}  // namespace

SYNERGOS_BENCH_SUITE("rpc",
                     "synergosd on loopback: unary baseline, trivial-plan overhead p50/p99, Plan throughput",
                     RunRpcBench);
