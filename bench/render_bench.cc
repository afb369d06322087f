// Renderer speed: a 1920x1080 frame with 2,000 grains, 2,000 arrows, a 200 x 100 colour map
// and a chart (target: render < 30 ms, PNG < 60 ms). Run: ./build/bench/furrow_benchmarks
// --benchmark_filter=Render (UseRealTime: wall time is what a run waits for).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <unistd.h>

#include "render/frame_sink.h"
#include "render/png_io.h"
#include "render/renderer.h"

namespace furrow {
namespace {

double Hash01(uint64_t k) {
  k = (k ^ (k >> 33)) * 0xff51afd7ed558ccdull;
  k = (k ^ (k >> 33)) * 0xc4ceb9fe1a85ec53ull;
  return ((k ^ (k >> 33)) >> 11) * (1.0 / 9007199254740992.0);
}

Frame BenchFrame() {
  Frame f;
  f.world = {-0.01, -0.01, 0.61, 0.31};
  f.title = "Inclined plate, A = 60\u00b0, V = 0.1 m/s";
  f.texts = {{"t = 0.512 s"}, {"x = 51.2 mm"}, {"drag = 123.4 N/m"}, {"lift = 61.7 N/m"}};
  // 2,000 grains of radius ~4.6 mm on a 50 x 40 lattice filling the bed to 0.2 m.
  for (int k = 0; k < 2000; ++k) {
    const int i = k % 50, j = k / 50;
    Circle c;
    c.x = 0.006 + i * 0.0118 + (j % 2) * 0.0059;
    c.y = 0.005 + j * 0.0049;
    c.r = 0.0045 + 0.001 * Hash01(k);
    c.value = Hash01(k + 7919) * 0.1;
    f.circles.push_back(c);
    f.arrows.items.push_back({c.x, c.y, 0.004 * std::cos(k * 0.1), 0.004 * std::sin(k * 0.1)});
  }
  f.circle_scale = {Colormap::kViridis, 0.0, 0.1, false, "speed", "m/s"};
  f.circle_alpha = 0.6;
  f.arrows.scale = 2.0;
  f.arrows.legend_length = 0.01;
  f.segments = {{0, 0, 0.6, 0, 0.004}, {0, 0, 0, 0.3, 0.004}, {0.6, 0, 0.6, 0.3, 0.004},
                {0.2, 0.12, 0.295, 0.285, 0.004, {0.75f, 0.12f, 0.1f, 1.0f}}};
  ScalarGrid g;
  g.nx = 200;
  g.ny = 100;
  g.cell_w = 0.003;
  g.cell_h = 0.003;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      // A smooth field like a coarse-grained one: a bump around the plate, 10% noise.
      const double d = std::hypot(i * 0.003 - 0.25, j * 0.003 - 0.15);
      g.values.push_back(std::pow(10.0, -5.0 + 4.5 * std::exp(-d / 0.06) + 0.1 * Hash01(j * 200 + i)));
    }
  }
  g.scale = {Colormap::kMagma, 1e-5, 1.0, true, "inertial number I", ""};
  g.contour_level = 1e-3;
  f.grid = g;
  Chart c;
  ChartSeries drag{"drag", {}, {}}, lift{"lift", {}, {}};
  for (int k = 0; k <= 1000; ++k) {
    const double x = 0.1 * k;
    drag.x.push_back(x);
    drag.y.push_back(120.0 * (1.0 - std::exp(-x / 14.0)) + 5.0 * std::sin(x));
    lift.x.push_back(x);
    lift.y.push_back(60.0 * (1.0 - std::exp(-x / 18.0)) + 3.0 * std::sin(x));
  }
  c.series = {drag, lift};
  c.x_label = "plate displacement x";
  c.x_unit = "mm";
  c.y_label = "force";
  c.y_unit = "N/m";
  f.chart = c;
  return f;
}

void BM_Render1080p(benchmark::State& state) {
  std::string error;
  auto r = Renderer::Create(1920, 1080, DefaultFontPath(), &error);
  if (!r) {
    state.SkipWithError(error.c_str());
    return;
  }
  const Frame frame = BenchFrame();
  Image image;
  r->Render(frame, &image);  // warm-up: glyphs, shader variants
  for (auto _ : state) {
    const std::string e = r->Render(frame, &image);
    if (!e.empty()) state.SkipWithError(e.c_str());
    benchmark::DoNotOptimize(image.rgba.data());
  }
}
BENCHMARK(BM_Render1080p)->Unit(benchmark::kMillisecond)->UseRealTime();

// One layer of the frame above at a time: 0 grains, 1 arrows, 2 grid, 3 chart, 4 nothing
// (the fixed cost: clear, margins, read-back). Where the time goes.
void BM_Render1080pLayer(benchmark::State& state) {
  std::string error;
  auto r = Renderer::Create(1920, 1080, DefaultFontPath(), &error);
  if (!r) {
    state.SkipWithError(error.c_str());
    return;
  }
  const Frame full = BenchFrame();
  Frame frame;
  frame.world = full.world;
  if (state.range(0) == 0) {
    frame.circles = full.circles;
    frame.circle_scale = full.circle_scale;
    frame.circle_alpha = full.circle_alpha;
  } else if (state.range(0) == 1) {
    frame.arrows = full.arrows;
  } else if (state.range(0) == 2) {
    frame.grid = full.grid;
  } else if (state.range(0) == 3) {
    frame.chart = full.chart;
  }
  Image image;
  r->Render(frame, &image);
  for (auto _ : state) r->Render(frame, &image);
}
BENCHMARK(BM_Render1080pLayer)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WritePng1080p(benchmark::State& state) {
  std::string error;
  auto r = Renderer::Create(1920, 1080, DefaultFontPath(), &error);
  if (!r) {
    state.SkipWithError(error.c_str());
    return;
  }
  Image image;
  r->Render(BenchFrame(), &image);
  PngOptions options;
  options.compression_level = static_cast<int>(state.range(0));
  const std::string path = "render_bench_" + std::to_string(getpid()) + ".png";
  for (auto _ : state) {
    const std::string e = WritePng(image, path, options);
    if (!e.empty()) state.SkipWithError(e.c_str());
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_WritePng1080p)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime();

// A run that renders every frame and hands it to the FrameSink (PNG on a background thread):
// the time per frame the simulation loop would wait.
void BM_RenderIntoFrameSink1080p(benchmark::State& state) {
  std::string error;
  auto r = Renderer::Create(1920, 1080, DefaultFontPath(), &error);
  if (!r) {
    state.SkipWithError(error.c_str());
    return;
  }
  const Frame frame = BenchFrame();
  FrameSink sink;
  FrameSinkOptions options;
  options.frames_dir = "render_bench_frames_" + std::to_string(getpid());
  if (std::string e = sink.Open(options, 1920, 1080); !e.empty()) {
    state.SkipWithError(e.c_str());
    return;
  }
  for (auto _ : state) {
    Image image;
    r->Render(frame, &image);
    sink.Submit(std::move(image));
  }
  sink.Close();
  for (int k = 1; k <= sink.frames_submitted(); ++k) std::remove(FramePath(options.frames_dir, k).c_str());
  std::remove(options.frames_dir.c_str());
}
BENCHMARK(BM_RenderIntoFrameSink1080p)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace furrow
