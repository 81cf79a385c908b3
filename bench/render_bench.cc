// Speed of the off-screen renderer: frames per second of `gaitopt render` at 640x480 (OSMesa,
// llvmpipe), end to end (the replay, the frames and ffmpeg's H.264 encoding), on the canonical
// walking gait of the main job: (V, D) = (0.5, 0.5), grids N = 8, 16, 32.
// Run: ./build/bench/render_bench   (figures in README, "Performance")
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "optimize/optimize.h"
#include "render/render.h"

namespace gaitopt::render {
namespace {

// CPU seconds of this process (every thread, llvmpipe's included) and of its waited-for children
// (ffmpeg): on a shared machine, frames per CPU second bound what the 2 cores give alone.
double CpuSeconds() {
  double s = 0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    ::getrusage(who, &u);
    s += u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return s;
}

struct Fixture {
  sim::Model model{sim::Model::DefaultPath()};
  OptimizeResult gait;
  Fixture() {
    ::unsetenv("DISPLAY");  // OSMesa only
    GaitProblem p;
    p.speed = 0.5;
    p.step_length = 0.5;
    gait = Optimize(p, SolveOptions());
  }
};

// Three steps (the default video) at 640x480, 30 fps, on `threads` render threads (0: all cores);
// reports frames per second of wall time, and frames per CPU second of the whole process and ffmpeg.
void BM_RenderVideo640x480(benchmark::State& state) {
  static const Fixture f;
  VideoOptions o;
  o.threads = static_cast<int>(state.range(0));
  const CostAnswer answer = AnswerCost(f.gait);
  const Caption caption{"walking", 0.5, 0.5, answer.value, answer.source};
  const std::string path = "/tmp/gaitopt_render_bench_" + std::to_string(::getpid()) + ".mp4";
  long frames = 0;
  const double cpu0 = CpuSeconds();
  for (auto _ : state) frames += RenderVideo(f.model, f.gait.problem, f.gait.z, caption, o, path);
  const double cpu = CpuSeconds() - cpu0;
  std::remove(path.c_str());
  state.counters["frames_per_second"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["frames_per_cpu_second"] = frames / cpu;
}
BENCHMARK(BM_RenderVideo640x480)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

}  // namespace
}  // namespace gaitopt::render

BENCHMARK_MAIN();
