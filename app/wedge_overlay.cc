#include "app/wedge_overlay.h"

#include <cmath>
#include <cstdio>

#include "engine/units.h"

namespace furrow {

WedgeOutline WedgeOutlineAt(const WedgeModelParams& params, const PlatePose& plate, double surface,
                            double x) {
  WedgeOutline w;
  const WedgePoint p = EvaluateWedge(params, x);
  w.h = p.h;
  w.theta = p.theta;
  w.lower = {plate.lower_x, plate.lower_y};
  // Up the face from the lower edge to h above the surface (Eq. 3's triangle against the
  // plate), then down the repose slope to the surface (Eq. 4's toe, Eq. 5's band end).
  const double rise = surface + p.h - plate.lower_y;
  w.top = {plate.lower_x + rise / std::tan(params.angle), surface + p.h};
  w.toe = {w.top.x + p.h / std::tan(params.repose), surface};
  return w;
}

namespace {

// The part of a convex polygon with x <= limit (sign = 1) or x >= limit (sign = -1):
// one step of Sutherland-Hodgman clipping.
std::vector<Point> ClipAtX(const std::vector<Point>& in, double limit, double sign) {
  std::vector<Point> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const Point& a = in[i];
    const Point& b = in[(i + 1) % in.size()];
    const bool a_in = sign * (limit - a.x) >= 0.0, b_in = sign * (limit - b.x) >= 0.0;
    if (a_in) out.push_back(a);
    if (a_in != b_in) {
      const double t = (limit - a.x) / (b.x - a.x);
      out.push_back({limit, a.y + t * (b.y - a.y)});
    }
  }
  return out;
}

}  // namespace

void AddWedgeModel(const WedgeModelParams& params, const Snapshot& s, Frame* frame) {
  if (!s.has_plate || !(s.plate_displacement > 0.0)) return;
  const WedgeOutline w = WedgeOutlineAt(params, s.plate, s.free_surface, s.plate_displacement);
  if (!std::isfinite(w.h) || !std::isfinite(w.theta)) return;
  Polygon wedge;
  // The model knows no walls: where its wedge would reach past them, it is cut there.
  wedge.points = ClipAtX(ClipAtX({w.lower, w.toe, w.top}, s.container_width, 1.0), 0.0, -1.0);
  if (wedge.points.size() < 3) return;
  wedge.fill = {0.10f, 0.35f, 0.95f, 0.28f};
  wedge.outline = {0.05f, 0.20f, 0.75f, 1.0f};
  wedge.outline_px = 2.5;
  char label[128];
  std::snprintf(label, sizeof label, "wedge model (Eqs. 3–5): h = %.0f mm, θ = %.1f°", 1e3 * w.h,
                Degrees(w.theta));
  wedge.label = label;
  frame->polygons.push_back(wedge);
}

std::string WedgeStillNote(std::optional<double> repose) {
  if (!repose) {
    return "No wedge model: no angle of repose was measured (set analysis.pile = true)";
  }
  char text[200];
  std::snprintf(text, sizeof text,
                "Blue: the wedge model of the paper (Eqs. 3–5) with the measured angle of repose "
                "α_r = %.0f°, over the grains",
                Degrees(*repose));
  return text;
}

Frame WedgeStillFrame(const Model& model, const RenderModel& render, const Snapshot& snapshot,
                      const std::vector<ForceLogRow>& history, const FrameOverlays& overlays,
                      std::optional<double> repose) {
  Frame frame = BuildFrame(model, render, snapshot, history, overlays);
  // The grains, the plate and the model: arrows would hide the wedge.
  frame.arrows = ArrowLayer();
  if (repose) AddWedgeModel(WedgeModelFor(model, *repose), snapshot, &frame);
  frame.notes = {WedgeStillNote(repose)};
  frame.note_lines = std::max(frame.note_lines, 1);
  return frame;
}

std::string RecordWedgeStill(const Model& model, const RenderModel& render, FrameRecorder& recorder,
                             const Snapshot& snapshot, const std::vector<ForceLogRow>& rows,
                             RunAnalysis* analysis, const std::string& path) {
  // alpha_r from the run's snapshots, before the final state adds its own.
  std::optional<double> repose;
  if (const Measured m = analysis ? analysis->MeasuredRepose() : Measured{}; m.ok()) {
    repose = m.value;
  }
  std::optional<SnapshotAnalysis> final_state;
  FrameOverlays overlays;
  if (analysis) {
    final_state = analysis->Analyse(snapshot);
    overlays = OverlaysOf(*final_state);
  }
  return recorder.RecordStill(WedgeStillFrame(model, render, snapshot, rows, overlays, repose),
                              path);
}

}  // namespace furrow
