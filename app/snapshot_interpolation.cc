#include "app/snapshot_interpolation.h"

#include <algorithm>
#include <unordered_map>

namespace furrow {

Snapshot InterpolateSnapshots(const Snapshot& a, const Snapshot& b, double x,
                              const std::vector<ForceLogRow>& rows) {
  const double span = b.plate_displacement - a.plate_displacement;
  const double w = span > 0.0 ? std::clamp((x - a.plate_displacement) / span, 0.0, 1.0) : 0.0;
  auto mix = [w](double p, double q) { return p + w * (q - p); };
  Snapshot s = a;
  s.plate_displacement = x;
  s.time = mix(a.time, b.time);  // the plate moves at constant speed
  s.drag = mix(a.drag, b.drag);
  s.lift = mix(a.lift, b.lift);
  // The plate translates along x at constant speed: place it at x exactly.
  s.plate = a.plate.Shifted(x - a.plate_displacement);
  s.contacts.clear();  // forces between snapshots are not known
  if (w > 0.0) {
    std::unordered_map<uint32_t, size_t> in_b;
    in_b.reserve(b.id.size());
    for (size_t k = 0; k < b.id.size(); ++k) in_b.emplace(b.id[k], k);
    const bool moved = b.dx.size() == b.id.size() && a.dx.size() == a.id.size();
    for (size_t k = 0; k < a.id.size(); ++k) {
      const auto it = in_b.find(a.id[k]);
      if (it == in_b.end()) continue;
      const size_t j = it->second;
      s.x[k] = mix(a.x[k], b.x[j]);
      s.y[k] = mix(a.y[k], b.y[j]);
      s.vx[k] = mix(a.vx[k], b.vx[j]);
      s.vy[k] = mix(a.vy[k], b.vy[j]);
      if (k < a.omega.size() && j < b.omega.size()) s.omega[k] = mix(a.omega[k], b.omega[j]);
      if (moved) {
        s.dx[k] = mix(a.dx[k], b.dx[j]);
        s.dy[k] = mix(a.dy[k], b.dy[j]);
      }
    }
  }
  // The force log is finer than the snapshots: the row at or before x.
  for (const ForceLogRow& r : rows) {
    if (r.time < 0.0) continue;
    if (r.plate_x > x + 1e-12) break;
    s.drag = r.drag;
    s.lift = r.lift;
  }
  return s;
}

}  // namespace furrow
