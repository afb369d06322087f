#include "engine/checkpoint.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "engine/errors.h"
#include "engine/fnv1a.h"
#include "engine/forces.h"
#include "engine/model.h"
#include "engine/neighbor_list.h"
#include "engine/state.h"

namespace furrow {

namespace {

constexpr char kMagic[8] = {'F', 'U', 'R', 'R', 'O', 'W', 'C', 'K'};
constexpr uint32_t kByteOrderMark = 0x01020304u;
constexpr size_t kHeaderBytes = sizeof kMagic + 4 + 4 + 8;

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  template <typename T>
  void PutVector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    Put(uint64_t(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

// Reads from a byte range that has already been checked against the header and the
// hash; every read is still bounds-checked so that no input can read past the end.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  template <typename T>
  T Get(const char* field) {
    T value;
    Need(sizeof value, field);
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return value;
  }
  template <typename T>
  std::vector<T> GetVector(const char* field) {
    const uint64_t count = Get<uint64_t>(field);
    if (count > (bytes_.size() - at_) / sizeof(T)) {
      Fail(std::string("the length of ") + field + " (" + std::to_string(count) +
           ") runs past the end of the data");
    }
    std::vector<T> v(count);
    std::memcpy(v.data(), bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return v;
  }
  bool AtEnd() const { return at_ == bytes_.size(); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError("checkpoint " + path_ + ": " + what);
  }

 private:
  void Need(size_t n, const char* field) const {
    if (bytes_.size() - at_ < n) Fail(std::string("data ends inside ") + field);
  }
  std::string_view bytes_;
  const std::string& path_;
  size_t at_ = 0;
};

// The Model constants the steps read; a checkpoint is only valid for the same values.
struct ModelField {
  const char* name;
  double (*value)(const Model&);
};
constexpr ModelField kModelFields[] = {
    {"dt", [](const Model& m) { return m.dt; }},
    {"gravity", [](const Model& m) { return m.gravity; }},
    {"beta (contact.restitution)", [](const Model& m) { return m.contact.beta; }},
    {"kn (contact.stiffness)", [](const Model& m) { return m.contact.kn; }},
    {"ks (contact.tangential_stiffness_ratio)", [](const Model& m) { return m.contact.ks; }},
    {"c_t / c_n (contact.tangential_damping)",
     [](const Model& m) { return m.contact.tangential_damping; }},
    {"m* (contact.damping_mass)", [](const Model& m) { return double(m.contact.average_mass); }},
    {"plate kn (plate.stiffness_factor)", [](const Model& m) { return m.plate.kn; }},
    {"plate ks", [](const Model& m) { return m.plate.ks; }},
    {"plate friction (plate.friction)", [](const Model& m) { return m.plate.friction; }},
    {"plate speed (plate.speed)", [](const Model& m) { return m.plate.speed; }},
    {"width (container.width)", [](const Model& m) { return m.width; }},
    {"height (container.height)", [](const Model& m) { return m.height; }},
    {"max_radius (grains.polydispersity)", [](const Model& m) { return m.grains.max_radius; }},
    {"skin (grains.radius)", [](const Model& m) { return m.skin; }},
    {"grain density (grains.density)", [](const Model& m) { return m.grains.density; }},
};

void PutBoundary(Writer& w, const BoundaryList& list) {
  w.PutVector(list.grain);
  w.PutVector(list.wall);
  w.PutVector(list.xi);
  w.PutVector(list.fx);
  w.PutVector(list.fy);
  w.PutVector(list.cx);
  w.PutVector(list.cy);
}

BoundaryList GetBoundary(Reader& r) {
  BoundaryList list;
  list.grain = r.GetVector<int32_t>("boundary grain");
  list.wall = r.GetVector<int32_t>("boundary wall");
  list.xi = r.GetVector<double>("boundary xi");
  list.fx = r.GetVector<double>("boundary fx");
  list.fy = r.GetVector<double>("boundary fy");
  list.cx = r.GetVector<double>("boundary cx");
  list.cy = r.GetVector<double>("boundary cy");
  return list;
}

// Everything the next steps index must be consistent, or they would read out of bounds.
void Validate(const Reader& r, const State& s) {
  const Grains& g = s.grains;
  const size_t n = g.x.size();
  auto same = [&](size_t size, size_t want, const char* what) {
    if (size != want) {
      r.Fail(std::string(what) + " has " + std::to_string(size) + " entries, expected " +
             std::to_string(want));
    }
  };
  same(g.id.size(), n, "grains.id");
  for (const auto* v : {&g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius,
                        &g.inv_mass, &g.inv_inertia, &g.x_ref, &g.y_ref, &s.x_build, &s.y_build}) {
    same(v->size(), n, "a grain array");
  }
  if (!s.kinematics.empty()) same(s.kinematics.size(), n, "kinematics");
  for (size_t k = 0; k < n; ++k) {
    if (!(g.radius[k] > 0.0) || !(g.inv_mass[k] > 0.0) || !(g.inv_inertia[k] > 0.0)) {
      r.Fail("grain " + std::to_string(k) + " has a radius, mass or inertia <= 0");
    }
  }
  const PairList& p = s.pairs;
  const size_t m = p.i.size();
  for (const auto* v : {&p.damping, &p.xi, &p.fx, &p.fy, &p.fs}) {
    same(v->size(), m, "a pair array");
  }
  same(p.j.size(), m, "pairs.j");
  for (size_t q = 0; q < m; ++q) {
    if (p.i[q] < 0 || p.j[q] <= p.i[q] || size_t(p.j[q]) >= n) {
      r.Fail("pair " + std::to_string(q) + " has grains out of range");
    }
  }
  same(p.i_start.size(), n + 1, "pairs.i_start");
  same(p.j_start.size(), n + 1, "pairs.j_start");
  same(p.j_pair.size(), m, "pairs.j_pair");
  for (const auto* start : {&p.i_start, &p.j_start}) {
    if ((*start)[0] != 0 || size_t((*start)[n]) != m) {
      r.Fail("a gather list's start does not span the pair list");
    }
    for (size_t k = 0; k < n; ++k) {
      if ((*start)[k + 1] < (*start)[k]) r.Fail("a gather list's start decreases");
    }
  }
  for (size_t k = 0; k < n; ++k) {
    for (int32_t q = p.i_start[k]; q < p.i_start[k + 1]; ++q) {
      if (p.i[q] != int32_t(k)) r.Fail("pairs.i_start does not match pairs.i");
    }
  }
  for (int32_t q : p.j_pair) {
    if (q < 0 || size_t(q) >= m) r.Fail("pairs.j_pair has a pair out of range");
  }
  auto check_list = [&](const BoundaryList& list, bool plate, const char* what) {
    const size_t c = list.grain.size();
    for (const auto* v : {&list.xi, &list.fx, &list.fy, &list.cx, &list.cy}) {
      same(v->size(), c, what);
    }
    same(list.wall.size(), c, what);
    for (size_t k = 0; k < c; ++k) {
      const int32_t w = list.wall[k];
      const bool wall_ok =
          plate ? w == kPlate : w == kWallLeft || w == kWallRight || w == kWallBottom;
      if (list.grain[k] < 0 || size_t(list.grain[k]) >= n || !wall_ok) {
        r.Fail(std::string(what) + " entry " + std::to_string(k) + " is out of range");
      }
    }
  };
  check_list(s.walls, false, "the wall list");
  check_list(s.plate_contacts, true, "the plate list");
  same(s.plate_contacts.at_edge.size(), s.plate_contacts.grain.size(), "the plate list's edges");
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("checkpoint " + path + ": cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("checkpoint " + path + ": read error");
  return bytes;
}

}  // namespace

void SaveCheckpoint(const std::string& path, const Simulation& sim) {
  const State& s = sim.state();
  const Model& model = sim.model();
  Writer w;
  for (const ModelField& f : kModelFields) w.Put(f.value(model));

  const Grains& g = s.grains;
  w.PutVector(g.id);
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius,
                        &g.inv_mass, &g.inv_inertia, &g.x_ref, &g.y_ref}) {
    w.PutVector(*v);
  }

  const PairList& p = s.pairs;
  w.PutVector(p.i);
  w.PutVector(p.j);
  for (const auto* v : {&p.damping, &p.xi, &p.fx, &p.fy, &p.fs}) w.PutVector(*v);
  w.PutVector(p.i_start);
  w.PutVector(p.j_start);
  w.PutVector(p.j_pair);
  PutBoundary(w, s.walls);
  PutBoundary(w, s.plate_contacts);
  w.PutVector(s.plate_contacts.at_edge);

  const Plate& pl = s.plate;
  const PlatePose& pose = pl.pose;
  w.Put(uint32_t(pl.present ? 1 : 0));
  for (double v : {pose.angle, pose.lower_x, pose.lower_y, pose.upper_x, pose.upper_y, pose.ux,
                   pose.uy, pose.length, pose.half_thickness, pl.vx, pl.displacement, pl.fx, pl.fy,
                   pl.edge_fx, pl.edge_fy, pl.x_at_build}) {
    w.Put(v);
  }
  w.Put(s.time);
  w.Put(s.plate_start_time);
  w.Put(s.step);
  const EnergyLedger& e = s.energy;
  for (double v : {e.plate_work, e.normal_damping, e.tangential_damping, e.sliding, e.drag})
    w.Put(v);
  w.Put(s.friction);
  w.Put(s.background_damping);
  w.PutVector(s.x_build);
  w.PutVector(s.y_build);
  w.Put(s.rebuilds);

  const std::string& payload = w.bytes();
  Writer file;
  file.bytes().append(kMagic, sizeof kMagic);
  file.Put(kCheckpointVersion);
  file.Put(kByteOrderMark);
  file.Put(uint64_t(payload.size()));
  file.bytes() += payload;
  file.Put(Fnv1a64(payload));

  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("checkpoint " + path + ": cannot open " + tmp);
    out.write(file.bytes().data(), std::streamsize(file.bytes().size()));
    out.flush();
    if (!out) throw IoError("checkpoint " + path + ": write to " + tmp + " failed");
  }
  std::error_code error;
  std::filesystem::rename(tmp, path, error);
  if (error) {
    std::filesystem::remove(tmp, error);
    throw IoError("checkpoint " + path + ": cannot rename " + tmp + ": " + error.message());
  }
}

Simulation LoadCheckpoint(const std::string& path, const Model& model) {
  const std::string bytes = ReadFile(path);
  auto fail = [&](const std::string& what) {
    throw InputError("checkpoint " + path + ": " + what);
  };
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    fail("not a furrow checkpoint (the file does not start with \"FURROWCK\")");
  }
  if (bytes.size() < kHeaderBytes) fail("truncated inside the header");
  Reader header(std::string_view(bytes).substr(sizeof kMagic, kHeaderBytes - sizeof kMagic), path);
  const auto version = header.Get<uint32_t>("version");
  const auto mark = header.Get<uint32_t>("byte-order mark");
  const auto payload_size = header.Get<uint64_t>("payload size");
  if (mark != kByteOrderMark) fail("written on a machine of the other byte order");
  if (version != kCheckpointVersion) {
    fail("format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kCheckpointVersion));
  }
  const uint64_t available = bytes.size() - kHeaderBytes;
  if (available < 8 || payload_size > available - 8) {
    fail("truncated: " + std::to_string(bytes.size()) + " bytes, the header announces " +
         std::to_string(payload_size + kHeaderBytes + 8));
  }
  if (payload_size != available - 8) fail("unexpected bytes after the end of the data");
  const std::string_view payload = std::string_view(bytes).substr(kHeaderBytes, payload_size);
  uint64_t stored_hash;
  std::memcpy(&stored_hash, bytes.data() + kHeaderBytes + payload_size, sizeof stored_hash);
  if (Fnv1a64(payload) != stored_hash) fail("corrupt (checksum mismatch)");

  Reader r(payload, path);
  Simulation sim(model, Snapshot{});
  for (const ModelField& f : kModelFields) {
    const double saved = r.Get<double>(f.name);
    if (!(saved == f.value(model))) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "written for another scene: model %s is %.17g in the file, %.17g here", f.name,
                    saved, f.value(model));
      fail(buf);
    }
  }

  State s;
  Grains& g = s.grains;
  g.id = r.GetVector<uint32_t>("grains.id");
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius,
                  &g.inv_mass, &g.inv_inertia, &g.x_ref, &g.y_ref}) {
    *v = r.GetVector<double>("a grain array");
  }

  PairList& p = s.pairs;
  p.i = r.GetVector<int32_t>("pairs.i");
  p.j = r.GetVector<int32_t>("pairs.j");
  for (auto* v : {&p.damping, &p.xi, &p.fx, &p.fy, &p.fs}) {
    *v = r.GetVector<double>("a pair array");
  }
  p.i_start = r.GetVector<int32_t>("pairs.i_start");
  p.j_start = r.GetVector<int32_t>("pairs.j_start");
  p.j_pair = r.GetVector<int32_t>("pairs.j_pair");
  s.walls = GetBoundary(r);
  s.plate_contacts = GetBoundary(r);
  s.plate_contacts.at_edge = r.GetVector<uint8_t>("plate contacts at_edge");

  Plate& pl = s.plate;
  PlatePose& pose = pl.pose;
  pl.present = r.Get<uint32_t>("plate.present") != 0;
  for (double* v : {&pose.angle, &pose.lower_x, &pose.lower_y, &pose.upper_x, &pose.upper_y,
                    &pose.ux, &pose.uy, &pose.length, &pose.half_thickness, &pl.vx,
                    &pl.displacement, &pl.fx, &pl.fy, &pl.edge_fx, &pl.edge_fy, &pl.x_at_build}) {
    *v = r.Get<double>("plate");
  }
  s.time = r.Get<double>("time");
  s.plate_start_time = r.Get<double>("plate_start_time");
  s.step = r.Get<int64_t>("step");
  for (double* v : {&s.energy.plate_work, &s.energy.normal_damping, &s.energy.tangential_damping,
                    &s.energy.sliding, &s.energy.drag}) {
    *v = r.Get<double>("energy ledger");
  }
  s.friction = r.Get<double>("friction");
  s.background_damping = r.Get<double>("background_damping");
  s.x_build = r.GetVector<double>("x_build");
  s.y_build = r.GetVector<double>("y_build");
  s.rebuilds = r.Get<int64_t>("rebuilds");
  if (!r.AtEnd()) fail("unexpected bytes after the last field");
  Validate(r, s);
  // What a step writes and its own end reads, sized for the lists (not saved: the next
  // step writes it before anything reads it).
  s.drag_dissipated.assign(s.grains.size(), 0.0);
  s.walls.dissipated.assign(s.walls.grain.size(), StepDissipation{});
  s.walls.at_edge.assign(s.walls.grain.size(), 0);
  s.plate_contacts.dissipated.assign(s.plate_contacts.grain.size(), StepDissipation{});
  for (BoundaryList* list : {&s.walls, &s.plate_contacts})
    SetBoundaryDamping(model, s.grains, *list);
  PrepareForceBuffers(s);
  sim.RestoreState(std::move(s));
  return sim;
}

}  // namespace furrow
