#include "engine/state.h"

namespace furrow {

namespace {
template <typename T>
size_t Bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
size_t Bytes(const BoundaryList& l) {
  return Bytes(l.grain) + Bytes(l.wall) + Bytes(l.xi) + Bytes(l.damping) + Bytes(l.fx) +
         Bytes(l.fy) + Bytes(l.cx) + Bytes(l.cy) + Bytes(l.dissipated) + Bytes(l.at_edge) +
         Bytes(l.chunk_dissipation);
}
}  // namespace

size_t StateBytes(const State& s) {
  const Grains& g = s.grains;
  size_t bytes = sizeof(State);
  for (const auto* v :
       {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius, &g.inv_mass,
        &g.inv_inertia, &g.x_ref, &g.y_ref, &s.x_build, &s.y_build, &s.drag_dissipated}) {
    bytes += Bytes(*v);
  }
  bytes += Bytes(g.id) + Bytes(s.kinematics);
  auto pair_bytes = [](const PairList& p) {
    size_t b = Bytes(p.i) + Bytes(p.j) + Bytes(p.i_start) + Bytes(p.j_start) + Bytes(p.j_pair);
    for (const auto* v : {&p.damping, &p.xi, &p.fx, &p.fy, &p.fs, &p.block_dissipation[0],
                          &p.block_dissipation[1]}) {
      b += Bytes(*v);
    }
    b += Bytes(p.chunk_dissipation);
    return b;
  };
  bytes += pair_bytes(s.pairs) + pair_bytes(s.list_build.old);
  bytes += Bytes(s.force_ring.fx) + Bytes(s.force_ring.fy) + Bytes(s.force_ring.fs);
  for (const ListPiece& piece : s.list_build.pieces) {
    bytes += Bytes(piece.i) + Bytes(piece.j) + Bytes(piece.origin);
  }
  const CellGrid& grid = s.list_build.grid;
  bytes += Bytes(grid.start) + Bytes(grid.grains) + Bytes(grid.cell_of) + Bytes(grid.fill);
  bytes += Bytes(s.list_build.j_fill);
  return bytes + Bytes(s.walls) + Bytes(s.plate_contacts);
}

}  // namespace furrow
