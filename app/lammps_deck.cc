#include "app/lammps_deck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/run_file.h"  // IoError
#include "engine/contact_law.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/plate.h"
#include "engine/time_step.h"

namespace furrow {

const char* Version();

double LammpsTsujiEta(double e) {
  // The polynomial of LAMMPS's pair granular (damping tsuji), in its own order of terms.
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e * e * e + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

double LammpsTsujiCoefficientFor(double eta) {
  // eta(e) falls from 1.2728 at e = 0 to ~3e-4 at e = 1: bisection to the last bit.
  if (!(eta <= LammpsTsujiEta(0.0) && eta >= LammpsTsujiEta(1.0))) {
    throw InputError("a normal damping 2 beta = " + std::to_string(eta) +
                     " is outside what LAMMPS's damping tsuji gives (" +
                     std::to_string(LammpsTsujiEta(1.0)) +
                     " to 1.2728, contact.restitution from ~0.09 to 1)");
  }
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200 && hi - lo > 0.0; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (LammpsTsujiEta(mid) > eta ? lo : hi) = mid;
  }
  return std::abs(LammpsTsujiEta(lo) - eta) <= std::abs(LammpsTsujiEta(hi) - eta) ? lo : hi;
}

LammpsSchedule MakeLammpsSchedule(const Scene& scene) {
  LammpsSchedule s;
  s.dt = SceneTimeStep(scene);
  // ReseatBed (engine/bed.cc): 500-step chunks while step < 1 s / dt.
  const int64_t reseat_max = int64_t(1.0 / s.dt);
  s.reseat_chunks = (reseat_max + s.reseat_chunk - 1) / s.reseat_chunk;
  s.relax_steps = scene.plate.relax_steps;
  s.plow_steps = int64_t(std::ceil(scene.plate.travel / (scene.plate.speed * s.dt)));
  s.log_every = std::max<int64_t>(1, std::llround(scene.output.log_interval / s.dt));
  // RunCommand checks for a snapshot after every chunk of the plow (multiples of log_every
  // and the last step) against the plate's displacement, summed step by step as the engine
  // sums it (AdvancePlate), so the snapshots fall on the same steps.
  const double every = scene.output.snapshot_interval;
  if (every > 0.0) {
    double displacement = 0.0, next = 0.0;
    const double step = scene.plate.speed * s.dt;
    s.snapshot_steps.push_back(0);
    next += every;
    for (int64_t k = 1; k <= s.plow_steps; ++k) {
      displacement += step;
      if (k % s.log_every != 0 && k != s.plow_steps) continue;
      if (displacement + 1e-12 < next) continue;
      s.snapshot_steps.push_back(k);
      next += every;
    }
  }
  return s;
}

namespace {

std::string G(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}
// A number inside a LAMMPS formula: parenthesised, so that a negative one is never read as
// a binary minus.
std::string P(double value) {
  std::string text = "(";
  text.append(G(value)).append(")");
  return text;
}

constexpr const char* kWrittenBy = "furrow export-lammps";

}  // namespace

LammpsExport MakeLammpsExport(const Scene& scene, const PreparedBed& bed,
                              const std::vector<std::string>& overrides,
                              const LammpsExportOptions& options) {
  LammpsExport out;
  const Model model = CompileModel(scene);
  if (model.contact.average_mass) {
    throw InputError(
        "contact.damping_mass = \"average\" has no LAMMPS counterpart (its pair styles damp "
        "with the reduced mass); export with the default \"reduced\"");
  }
  const LammpsSchedule sched = MakeLammpsSchedule(scene);
  auto& params = out.parameters;
  auto param = [&](const std::string& name, double value, const std::string& unit,
                   const std::string& source) {
    params.push_back({name, value, unit, source});
    return G(value);
  };

  // Contact law: per-pair damping eta sqrt(m_eff k) with eta = 2 beta (see LammpsTsujiEta).
  // Elastic grains (e = 1) have no dashpot: `damping velocity` with a zero coefficient.
  const double eta = 2.0 * model.contact.beta;
  const bool elastic = eta == 0.0;
  const double tsuji = elastic ? 0.0 : LammpsTsujiCoefficientFor(eta);
  const std::string kn = param("grain K_n", model.contact.kn, "N/m", "contact.stiffness");
  const std::string ks = param("grain K_s", model.contact.ks, "N/m",
                               "contact.stiffness * contact.tangential_stiffness_ratio");
  param("beta", model.contact.beta, "-", "-ln e / sqrt(pi^2 + ln^2 e), e = contact.restitution");
  const std::string tsuji_text =
      param("tsuji damping coefficient", tsuji, "-",
            "solves LAMMPS's tsuji polynomial eta(c) = 2 beta = " + G(eta) +
                " (eta(c) - 2 beta = " + G(LammpsTsujiEta(tsuji) - eta) +
                "), so c_n = 2 beta sqrt(m_eff K_n) per pair");
  const std::string xgt = param("x_gamma_t (c_t / c_n)", model.contact.tangential_damping, "-",
                                "contact.tangential_damping");
  const std::string mu = param("grain mu", scene.contact.friction, "-", "contact.friction");
  const std::string plate_kn =
      param("plate K_n", model.plate.kn, "N/m", "contact.stiffness * plate.stiffness_factor");
  const std::string plate_ks =
      param("plate K_s", model.plate.ks, "N/m", "grain K_s * plate.stiffness_factor");
  const std::string plate_mu = param("plate mu", model.plate.friction, "-", "plate.friction");
  const std::string rho = param("grain density", scene.grains.density, "kg/m^3",
                                "grains.density (disks 1 m long: m = rho pi r^2, I = m r^2 / 2)");
  const std::string dt =
      param("timestep", sched.dt, "s", scene.time.dt > 0.0 ? "time.dt" : "time.dt_fraction * t_c");
  const std::string width = param("right wall x", scene.container.width, "m", "container.width");
  param("container height", scene.container.height, "m", "container.height (box top)");
  const std::string gravity = param("gravity", kGravity, "m/s^2", "furrow's g, along -y");
  const std::string skin =
      param("neighbour skin", model.skin, "m", "neighbors.skin x grains.radius");
  const std::string drag = param("pour drag gamma", model.bed.drag, "1/s",
                                 "bed.drag: -gamma m v while re-seating and relaxing");
  param("re-seat chunk", double(sched.reseat_chunk), "steps", "ReseatBed (engine/bed.cc)");
  param("re-seat chunks at most", double(sched.reseat_chunks), "-",
        "ReseatBed: 1 s of simulated time");
  param("re-seat rest", sched.reseat_kinetic_energy, "J per grain", "ReseatBed");

  // The plate where furrow puts it: from the free surface of the bed as obtained.
  out.plate = PlacePlate(model.plate.shape, bed.free_surface);
  const PlatePose& p = out.plate;
  param("free surface", bed.free_surface, "m", "FreeSurfaceHeight of the bed");
  param("plate lower end x", p.lower_x, "m",
        "PlacePlate: plate.rear_gap, plate.angle, plate.thickness");
  param("plate lower end y", p.lower_y, "m",
        "PlacePlate: free surface - plate.depth + thickness / 2");
  param("plate direction x", p.ux, "-", "cos plate.angle");
  param("plate direction y", p.uy, "-", "sin plate.angle");
  param("plate length", p.length, "m",
        "PlacePlate: (plate.depth + plate.height_above_surface - thickness) / sin A");
  const double a = p.half_thickness;
  param("plate disk radius", a, "m", "plate.thickness / 2 (the capsule's end caps)");
  const double spacing_asked =
      options.disc_spacing > 0.0 ? options.disc_spacing : 0.25 * scene.plate.thickness;
  const int segments = std::max(1, int(std::ceil(p.length / spacing_asked)));
  out.plate_discs = segments + 1;
  param("plate disk spacing", p.length / segments, "m",
        options.disc_spacing > 0.0 ? "--disc-spacing (rounded to fit the length)"
                                   : "plate.thickness / 4 (rounded to fit the length)");
  param("plate disks", double(out.plate_discs), "-", "length / spacing + 1");
  const std::string speed = param("plate speed V", scene.plate.speed, "m/s", "plate.speed");
  param("relax steps", double(sched.relax_steps), "steps", "plate.relax_steps");
  param("plow steps", double(sched.plow_steps), "steps", "ceil(plate.travel / (V dt))");
  param("log every", double(sched.log_every), "steps", "round(output.log_interval / dt)");
  param("snapshots", double(sched.snapshot_steps.size()), "-",
        "output.snapshot_interval of travel, at the steps furrow takes them");

  // bed.data: the grains (ids furrow id + 1), velocities and spins.
  const Snapshot& g = bed.grains;
  const size_t n = g.x.size();
  double r_max = 0.0;
  for (double r : g.radius) r_max = std::max(r_max, r);
  const double margin = 4.0 * std::max(r_max, a);
  {
    std::string& d = out.bed_data;
    d += "LAMMPS data file: the bed of scene '" + scene.name + "' (seed " +
         std::to_string(scene.seed) + "), " + kWrittenBy + " " + Version() + "\n\n";
    d += std::to_string(n) + " atoms\n2 atom types\n\n";
    d += G(-margin) + " " + G(scene.container.width + margin) + " xlo xhi\n";
    d += G(-margin) + " " + G(scene.container.height + margin) + " ylo yhi\n";
    d += "-0.5 0.5 zlo zhi\n\n";
    // The density column is the material density; the deck sets the disk mass from it.
    d += "Atoms # sphere\n\n";
    for (size_t k = 0; k < n; ++k) {
      const uint32_t id = g.id.size() == n ? g.id[k] : uint32_t(k);
      d += std::to_string(id + 1) + " 1 " + G(2.0 * g.radius[k]) + " " + rho + " " + G(g.x[k]) +
           " " + G(g.y[k]) + " 0\n";
    }
    d += "\nVelocities\n\n";
    for (size_t k = 0; k < n; ++k) {
      const uint32_t id = g.id.size() == n ? g.id[k] : uint32_t(k);
      auto at = [&](const std::vector<double>& v) { return v.size() == n ? v[k] : 0.0; };
      d += std::to_string(id + 1) + " " + G(at(g.vx)) + " " + G(at(g.vy)) + " 0 0 0 " +
           G(at(g.omega)) + "\n";
    }
  }
  // plate.lmp: the disks on the centre line, both ends included (their caps are the capsule's).
  out.plate_atoms = "# The plate: " + std::to_string(out.plate_discs) + " frozen disks of radius " +
                    G(a) + " m on its centre line (" + kWrittenBy + ")\n";
  for (int k = 0; k <= segments; ++k) {
    const double s = p.length * k / segments;
    out.plate_atoms += "create_atoms 2 single " + G(p.lower_x + s * p.ux) + " " +
                       G(p.lower_y + s * p.uy) + " 0.0 units box\n";
  }

  // in.furrow
  std::string& D = out.deck;
  auto line = [&D](const std::string& text) { D += text + "\n"; };
  const std::string law_tail = elastic ? " damping velocity" : " damping tsuji";
  const std::string grain_law = "hooke " + kn + " " + tsuji_text + " tangential linear_history " +
                                ks + " " + xgt + " " + mu + law_tail;
  const std::string plate_law = "hooke " + plate_kn + " " + tsuji_text +
                                " tangential linear_history " + plate_ks + " " + xgt + " " +
                                plate_mu + law_tail;
  const std::string row =
      "\"$(v_t:%.17g) $(v_px:%.17g) $(v_drag:%.17g) $(v_lift:%.17g) "
      "$(c_ke:%.17g) $(step)\"";
  line("# in.furrow: scene '" + scene.name + "' (seed " + std::to_string(scene.seed) + "), " +
       kWrittenBy + " " + Version() + ".");
  line("# Run in this folder: lmp -in in.furrow   (LAMMPS with GRANULAR; tested with 29 Sep 2021");
  line("# Update 2). The same steps as furrow run: re-seat the bed, insert the plate, relax,");
  line("# plow. Every number is listed with its source in README; SI units; forces per metre");
  line("# of cylinder length, like furrow's.");
  line("");
  line("units           si");
  line("dimension       2");
  line("boundary        f f p");
  line("atom_style      sphere");
  line("atom_modify     map array");
  line("comm_modify     vel yes");
  line("newton          off");
  line("read_data       bed.data");
  line("# read_data gives a sphere's mass; furrow's grains are disks 1 m long: m = rho pi r^2.");
  line("set             type 1 density/disc " + rho);
  line("group           grains type 1");
  line("timestep        " + dt);
  line("neighbor        " + skin + " bin");
  line("neigh_modify    delay 0 every 1 check yes exclude type 2 2");
  line("");
  line("# Paper Eq. 2: hooke normal, damping eta sqrt(m_eff k) with eta = 2 beta (tsuji), a");
  line("# linear_history tangential spring with a dashpot x_gamma_t c_n, capped at mu F_n.");
  line("pair_style      granular");
  line("pair_coeff      1 1 " + grain_law);
  line("pair_coeff      1 2 " + plate_law);
  line("pair_coeff      2 2 " + plate_law);
  line("fix             walls grains wall/gran granular " + grain_law + " xplane 0.0 " + width);
  line("fix             floor grains wall/gran granular " + grain_law + " yplane 0.0 NULL");
  line("fix             integrate grains nve/sphere disc");
  line("fix             gravity grains gravity " + gravity + " vector 0 -1 0");
  line("fix             flat all enforce2d");
  line("");
  line("compute         props all property/atom radius omegaz");
  line("variable        ke_atom atom 0.5*mass*(vx*vx+vy*vy)+0.25*mass*c_props[1]^2*c_props[2]^2");
  line("compute         ke grains reduce sum v_ke_atom");
  line("variable        ke_per_grain equal c_ke/count(grains)");
  line("thermo_style    custom step atoms c_ke");
  line("thermo          " + std::to_string(sched.reseat_chunk));
  line("");
  line("# 1. Re-seat the bed (it has no contact history) under the run's friction and the");
  line("#    pour's drag -gamma m v until at rest (ReseatBed).");
  line("variable        pour_fx atom -" + drag + "*mass*vx");
  line("variable        pour_fy atom -" + drag + "*mass*vy");
  line("fix             pour grains addforce v_pour_fx v_pour_fy 0.0");
  line("print           \"furrow: phase reseat\"");
  line("variable        reseat loop " + std::to_string(sched.reseat_chunks));
  line("label           reseat_loop");
  line("run             " + std::to_string(sched.reseat_chunk));
  line("if              \"${ke_per_grain} < " + G(sched.reseat_kinetic_energy) +
       "\" then \"jump SELF reseat_done\"");
  line("next            reseat");
  line("jump            SELF reseat_loop");
  line("label           reseat_done");
  line("");
  line("# 2. Insert the plate: remove the grains closer to its centre line than r + " + G(a) +
       " m,");
  line("#    then place its frozen disks (fix freeze: pair granular then damps with m_eff = the");
  line("#    grain's mass, as furrow does for a wall or the plate).");
  line("variable        along atom (x-" + P(p.lower_x) + ")*" + P(p.ux) + "+(y-" + P(p.lower_y) +
       ")*" + P(p.uy));
  line("variable        s atom v_along*(v_along>0)*(v_along<" + P(p.length) + ")+" + P(p.length) +
       "*(v_along>=" + P(p.length) + ")");
  line("variable        under atom sqrt((x-" + P(p.lower_x) + "-v_s*" + P(p.ux) + ")^2+(y-" +
       P(p.lower_y) + "-v_s*" + P(p.uy) + ")^2)<c_props[1]+" + P(a));
  line("group           under variable under");
  line("delete_atoms    group under compress no");
  line("include         plate.lmp");
  line("set             type 2 diameter " + G(2.0 * a));
  line("set             type 2 density/disc " + rho);
  line("group           plate type 2");
  line("velocity        plate set 0.0 0.0 0.0");
  line("fix             hold plate freeze");
  line("variable        drag equal -f_hold[1]");
  line("variable        lift equal f_hold[2]");
  line("");
  line("# 3. Relax with the plate at rest, still under the drag. Rows of rows.txt: time (s, 0 =");
  line("#    the plate starts), plate displacement (m), drag (N, opposing +x), lift (N, up),");
  line("#    kinetic energy (J), step; every " + std::to_string(sched.log_every) +
       " steps, as furrow logs.");
  line("print           \"furrow: phase relax\"");
  line("variable        relax0 equal $(step)");
  line("variable        plow0 equal ${relax0}+" + std::to_string(sched.relax_steps));
  line("variable        t equal (step-v_plow0)*" + P(sched.dt));
  line("variable        px equal (step-v_plow0)*(step>v_plow0)*" + P(scene.plate.speed * sched.dt));
  line("variable        next_relax_row equal v_relax0+" + std::to_string(sched.log_every) +
       "*(floor((step-v_relax0)/" + std::to_string(sched.log_every) + ")+1)");
  line("fix             rows all print v_next_relax_row " + row +
       " file rows.txt screen no title \"# time_s plate_x_m drag_N lift_N kinetic_energy_J "
       "step\"");
  if (sched.relax_steps > 0) line("run             " + std::to_string(sched.relax_steps));
  line("unfix           rows");
  line("");
  line("# 4. Plow: the drag off, the plate moved at V along +x; snapshots of the grains at the");
  line("#    plate displacements furrow takes them (id x y vx vy omegaz radius mass).");
  line("print           \"furrow: phase plow\"");
  line("unfix           pour");
  line("print           " + row + " append rows.txt screen no");
  line("fix             drive plate move linear " + speed + " 0.0 0.0");
  line("variable        next_plow_row equal v_plow0+" + std::to_string(sched.log_every) +
       "*(floor((step-v_plow0)/" + std::to_string(sched.log_every) + ")+1)");
  line("fix             rows all print v_next_plow_row " + row +
       " append rows.txt screen no title \"# plowing\"");
  const std::string dump_columns =
      " id x y vx vy omegaz radius mass modify sort id format float %.17g";
  int64_t done = 0;
  int index = 0;
  auto snapshot = [&] {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%05d.dump", index++);
    line("write_dump      grains custom " + std::string(name) + dump_columns);
  };
  for (int64_t k : sched.snapshot_steps) {
    if (k > done) line("run             " + std::to_string(k - done));
    done = k;
    snapshot();
  }
  if (sched.plow_steps > done) line("run             " + std::to_string(sched.plow_steps - done));
  if (sched.plow_steps % sched.log_every != 0)
    line("print           " + row + " append rows.txt screen no");
  line("print           \"furrow: phase done\"");

  // scene.toml, export.json, README
  out.scene_text = scene.source_text;
  nlohmann::json j;
  j["format"] = "furrow-lammps-export 1";
  j["furrow_version"] = Version();
  j["scene_path"] = scene.source_path;
  j["scene_text"] = scene.source_text;
  j["overrides"] = overrides;
  j["seed"] = scene.seed;
  j["dt"] = sched.dt;
  j["free_surface"] = bed.free_surface;
  j["packing_fraction"] = bed.packing_fraction;
  j["bed_grains"] = n;
  j["bed_note"] = bed.note;
  j["relax_steps"] = sched.relax_steps;
  j["plow_steps"] = sched.plow_steps;
  j["log_every"] = sched.log_every;
  j["snapshot_steps"] = sched.snapshot_steps;
  j["plate_discs"] = out.plate_discs;
  out.export_json = j.dump(2) + "\n";

  std::string& R = out.readme;
  R += "LAMMPS export of scene '" + scene.name + "' (seed " + std::to_string(scene.seed) + ")\n";
  R += "written by " + std::string(kWrittenBy) + " " + Version() + "\n\n";
  R += "Run: lmp -in in.furrow   (in this folder; LAMMPS with the GRANULAR package)\n";
  R += "Back to furrow: furrow import-lammps THIS_FOLDER -o RUN_DIR\n\n";
  R += "Bed: " + std::to_string(n) + " grains, " + bed.note + "\n";
  if (!overrides.empty()) {
    R += "Overrides:";
    for (const std::string& o : overrides) R += " " + o;
    R += "\n";
  }
  R += "\nEvery number of in.furrow, bed.data and plate.lmp (SI units):\n\n";
  for (const LammpsParameter& q : params) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, "  %-28s %-24s %-12s %s\n", q.name.c_str(),
                  G(q.value).c_str(), q.unit.c_str(), q.source.c_str());
    R += buffer;
  }
  R += "\nWhere the two models differ: docs/VALIDATION.md of furrow.\n";
  return out;
}

void WriteLammpsExport(const std::string& dir, const LammpsExport& e) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create the folder: " + ec.message());
  const std::pair<const char*, const std::string*> files[] = {
      {"in.furrow", &e.deck},        {"bed.data", &e.bed_data},       {"plate.lmp", &e.plate_atoms},
      {"scene.toml", &e.scene_text}, {"export.json", &e.export_json}, {"README", &e.readme}};
  for (const auto& [name, text] : files) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << *text;
    out.close();
    if (!out) throw IoError(path + ": cannot write");
  }
}

}  // namespace furrow
