// Cost of the run's output sinks per force-log row, and of one snapshot write.
// Run: build/bench/furrow_benchmarks --benchmark_filter='RunFile|ForceCsv|Progress'
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "app/force_csv.h"
#include "app/progress.h"
#include "app/run_file.h"

namespace furrow {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("furrow_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

ForceLogRow Row(int64_t k) {
  return {k * 6.2e-5, k * 6.2e-6, 10.0 + std::sin(k * 1e-3), 3.0 + std::cos(k * 1e-3),
          1e-3,       0.01,       6000 + (k & 63),           k};
}

// One run.h5 per iteration batch; rows buffered 256 at a time and flushed (H5Fflush) with them.
void BM_RunFileAppend(benchmark::State& state) {
  const std::string path = TempPath("append.h5");
  RunFile file = RunFile::Create(path, RunMeta{});
  int64_t k = 0;
  for (auto _ : state) file.Append(Row(k++));
  file.Close();
  state.SetItemsProcessed(state.iterations());
  std::filesystem::remove(path);
}
BENCHMARK(BM_RunFileAppend);

void BM_ForceCsvAppend(benchmark::State& state) {
  const std::string path = TempPath("forces.csv");
  ForceCsv csv = ForceCsv::Create(path, ForceCsvHeader{});
  int64_t k = 0;
  for (auto _ : state) csv.Append(Row(k++));
  csv.Close();
  state.SetItemsProcessed(state.iterations());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ForceCsvAppend);

// A snapshot of n grains with contacts (about 2 per grain), written then flushed.
void BM_RunFileWriteSnapshot(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Snapshot s;
  for (int k = 0; k < n; ++k) {
    s.id.push_back(k);
    s.x.push_back(0.01 * (k % 60));
    s.y.push_back(0.01 * (k / 60));
    s.vx.push_back(std::sin(k));
    s.vy.push_back(std::cos(k));
    s.omega.push_back(0.1 * k);
    s.radius.push_back(0.005);
    s.mass.push_back(0.2);
    s.dx.push_back(1e-4 * k);
    s.dy.push_back(-1e-4 * k);
    s.contacts.push_back({k, k + 1, 1.0, 2.0, 0.1, 0.2});
    s.contacts.push_back({k, kPlate, 1.0, 2.0, 0.1, 0.2});
  }
  const std::string path = TempPath("snapshots.h5");
  RunFile file = RunFile::Create(path, RunMeta{});
  for (auto _ : state) file.WriteSnapshot(s);
  file.Close();
  state.SetItemsProcessed(state.iterations() * n);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RunFileWriteSnapshot)->Arg(3000)->Unit(benchmark::kMillisecond);

// What the run loop pays per step for progress reporting (plain mode, to /dev/null).
void BM_ProgressUpdate(benchmark::State& state) {
  std::FILE* null = std::fopen("/dev/null", "w");
  {
    ProgressOptions options;
    options.mode = ProgressOptions::Mode::kPlain;
    ProgressReporter progress(null, options);
    progress.BeginPhase("plowing", int64_t{1} << 40);
    int64_t step = 0;
    for (auto _ : state) {
      ++step;
      progress.Update(step, step * 6.2e-5);
    }
  }
  std::fclose(null);
}
BENCHMARK(BM_ProgressUpdate);

}  // namespace
}  // namespace furrow
