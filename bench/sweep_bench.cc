// The scheduling rank's work per finished cell of an MPI map (mpi/mpi_sweep.cc): parse the
// message, decode the cell, write its line to cells.jsonl and flush. With R ranks finishing a cell
// each every t seconds, rank 0 spends R / t times this per second on bookkeeping.
// Run: ./build/bench/sweep_bench   (figure in docs/gait-map.md, "On many processes")
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "map/sweep.h"

namespace gaitopt {
namespace {

// A cell as the map's default options leave it at (0.5, 0.5): grids 8, 16, 32 and one added by
// refinement, so its decision vector is the finest grid's.
const SweepCell& DefaultCell() {
  static const SweepCell cell = [] {
    SweepSpec spec;
    spec.speeds = {0.5};
    spec.steps = {0.5};
    spec.solve.intervals = {8, 16, 32};
    spec.solve.starts = 3;
    spec.solve.starts_on_every_grid = false;
    spec.solve.refine_tol = 2.5e-4;
    return SolveCell(spec, 0, 0, std::nullopt);
  }();
  return cell;
}

void BM_SchedulerCell(benchmark::State& state) {
  const std::string message = nlohmann::json{{"cell", SweepCellJson(DefaultCell())}}.dump();
  const std::string path = (std::filesystem::temp_directory_path() / "gaitopt_sweep_bench.jsonl").string();
  std::ofstream out(path, std::ios::trunc);
  for (auto _ : state) {
    const nlohmann::json received = nlohmann::json::parse(message);
    const SweepCell cell = SweepCellFromJson(received["cell"]);
    benchmark::DoNotOptimize(cell.cost);
    out << received["cell"].dump() << "\n" << std::flush;
  }
  state.counters["message_bytes"] = static_cast<double>(message.size());
  state.counters["knots"] = static_cast<double>(DefaultCell().knots.back());
  out.close();
  std::filesystem::remove(path);
}
BENCHMARK(BM_SchedulerCell)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gaitopt

BENCHMARK_MAIN();
