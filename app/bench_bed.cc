#include "app/bench_bed.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "app/bed_cache.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/neighbor_list.h"

namespace furrow {

PreparedBed TileBed(const PreparedBed& tile, double width, int copies) {
  const Snapshot& t = tile.grains;
  const size_t n = t.x.size();
  uint32_t ids = 0;
  for (uint32_t id : t.id) ids = std::max(ids, id + 1);
  const uint64_t largest_id = uint64_t(ids) * uint64_t(copies) - 1;
  if (largest_id > UINT32_MAX || IsBoundaryKeyId(uint32_t(largest_id))) {
    throw InputError("bench: " + std::to_string(copies) + " copies of a bed of " +
                     std::to_string(n) + " grains need more grain ids than there are");
  }
  PreparedBed bed = tile;
  Snapshot& s = bed.grains;
  s.container_width = width * copies;
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.omega, &s.radius, &s.mass, &s.dx, &s.dy}) {
    v->clear();
    v->reserve(n * copies);
  }
  s.id.clear();
  bed.history.clear();
  const uint32_t left = BoundaryKeyId(kWallLeft), right = BoundaryKeyId(kWallRight);
  for (int c = 0; c < copies; ++c) {
    const uint32_t offset = uint32_t(c) * ids;
    for (size_t k = 0; k < n; ++k) {
      s.id.push_back(t.id[k] + offset);
      s.x.push_back(t.x[k] + c * width);
      s.y.push_back(t.y[k]);
      s.vx.push_back(t.vx[k]);
      s.vy.push_back(t.vy[k]);
      s.omega.push_back(t.omega[k]);
      s.radius.push_back(t.radius[k]);
      s.mass.push_back(t.mass[k]);
      s.dx.push_back(0.0);
      s.dy.push_back(0.0);
    }
    for (const ContactHistory& h : tile.history) {
      // A wall between two copies is gone: its springs with it.
      if ((h.b == left && c > 0) || (h.b == right && c < copies - 1)) continue;
      bed.history.push_back({h.a + offset, IsBoundaryKeyId(h.b) ? h.b : h.b + offset, h.xi});
    }
  }
  return bed;
}

BenchBed MakeBenchBed(const Scene& scene, int64_t grains) {
  BenchBed out;
  out.scene = scene;
  const double own = EstimatedGrainCount(scene);
  if (double(grains) < own) {
    // A narrower box of the same depth, prepared (and cached) like any bed.
    out.scene.container.width = scene.container.width * double(grains) / own;
    const Model model = CompileModel(out.scene);
    out.bed = CachedBedSource(out.scene)(model, {});
  } else {
    const Model model = CompileModel(scene);
    const PreparedBed tile = CachedBedSource(scene)(model, {});
    out.copies = std::max(1, int(std::lround(double(grains) / double(tile.grains.x.size()))));
    out.scene.container.width = scene.container.width * out.copies;
    out.bed = out.copies == 1 ? tile : TileBed(tile, scene.container.width, out.copies);
  }
  if (!out.bed.settled && !out.bed.from_cache) {
    throw IoError("bench: the bed of about " + std::to_string(grains) +
                  " grains did not settle: " + out.bed.note);
  }
  return out;
}

}  // namespace furrow
