// The exported LAMMPS deck is complete and self-consistent: it is parsed back here and every
// number is checked against the scene it came from (no LAMMPS needed).
#include "app/lammps_deck.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "app/bed_file.h"
#include "app/scene_file.h"
#include "engine/contact_law.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/time_step.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

double Num(const std::string& text) {
  size_t used = 0;
  const double v = std::stod(text, &used);
  EXPECT_EQ(used, text.size()) << text;
  return v;
}

// The deck as a list of commands (comments and blank lines dropped).
struct Deck {
  std::vector<std::vector<std::string>> commands;
  explicit Deck(const std::string& text) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      commands.push_back(Words(line));
    }
  }
  // The commands whose first words are `head`.
  std::vector<std::vector<std::string>> Find(const std::vector<std::string>& head) const {
    std::vector<std::vector<std::string>> found;
    for (const auto& c : commands) {
      if (c.size() >= head.size() && std::equal(head.begin(), head.end(), c.begin())) {
        found.push_back(c);
      }
    }
    return found;
  }
  std::vector<std::string> One(const std::vector<std::string>& head) const {
    const auto found = Find(head);
    EXPECT_EQ(found.size(), 1u) << head[0] << " " << (head.size() > 1 ? head[1] : "");
    return found.empty() ? std::vector<std::string>{} : found.front();
  }
};

// The value after `key` in a command.
std::string After(const std::vector<std::string>& c, const std::string& key, int offset = 1) {
  auto it = std::find(c.begin(), c.end(), key);
  EXPECT_NE(it, c.end()) << key;
  if (it == c.end() || it + offset >= c.end()) return "";
  return *(it + offset);
}

Scene PaperScene(const std::vector<std::string>& overrides = {}) {
  SceneLoad load =
      LoadSceneFile(std::string(FURROW_SOURCE_DIR) + "/scenes/paper/A60_V0.10.toml", overrides);
  EXPECT_TRUE(load.scene.has_value());
  return *load.scene;
}

// A few grains on the floor: enough for the deck, which only lists them.
PreparedBed SmallBed() {
  PreparedBed bed;
  for (int k = 0; k < 40; ++k) {
    bed.grains.id.push_back(uint32_t(k));
    bed.grains.x.push_back(0.01 + 0.0145 * k);
    bed.grains.y.push_back(0.005 + 0.001 * (k % 3));
    bed.grains.radius.push_back(0.004 + 0.0001 * (k % 20));
  }
  bed.free_surface = 0.2;
  bed.note = "test bed";
  return bed;
}

// The granular law of a pair_coeff or fix wall/gran line, checked against the scene.
void ExpectLaw(const std::vector<std::string>& c, double kn, double ks, double mu,
               const Scene& scene) {
  const double beta = DampingRatio(scene.contact.restitution);
  EXPECT_EQ(Num(After(c, "hooke")), kn);
  // damping tsuji: LAMMPS damps with eta(coefficient) sqrt(m_eff k_n); furrow with 2 beta.
  EXPECT_NEAR(LammpsTsujiEta(Num(After(c, "hooke", 2))), 2.0 * beta, 1e-14);
  EXPECT_EQ(After(c, "damping"), "tsuji");
  EXPECT_EQ(After(c, "tangential"), "linear_history");
  EXPECT_EQ(Num(After(c, "tangential", 2)), ks);
  EXPECT_EQ(Num(After(c, "tangential", 3)), scene.contact.tangential_damping);
  EXPECT_EQ(Num(After(c, "tangential", 4)), mu);
  EXPECT_EQ(std::count(c.begin(), c.end(), "rolling"), 0);
  EXPECT_EQ(std::count(c.begin(), c.end(), "twisting"), 0);
}

TEST(LammpsTsuji, InverseGivesFurrowsDampingToTheLastBits) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.95}) {
    const double eta = 2.0 * DampingRatio(e);
    const double c = LammpsTsujiCoefficientFor(eta);
    EXPECT_GT(c, 0.0);
    EXPECT_LT(c, 1.0);
    EXPECT_NEAR(LammpsTsujiEta(c), eta, 1e-15) << e;
  }
  // Below e ~ 0.09, 2 beta exceeds eta(0): LAMMPS cannot damp that much this way.
  EXPECT_THROW(LammpsTsujiCoefficientFor(2.0 * DampingRatio(0.05)), InputError);
  // LAMMPS's own numbers: eta(0) and eta(1).
  EXPECT_DOUBLE_EQ(LammpsTsujiEta(0.0), 1.2728);
  EXPECT_NEAR(LammpsTsujiEta(1.0), 3e-4, 1e-12);
}

TEST(LammpsDeck, EveryNumberIsTracedFromTheScene) {
  const Scene scene = PaperScene();
  const Model model = CompileModel(scene);
  const LammpsExport e = MakeLammpsExport(scene, SmallBed(), {"seed=1"});
  const Deck deck(e.deck);

  EXPECT_EQ(deck.One({"units"})[1], "si");
  EXPECT_EQ(deck.One({"dimension"})[1], "2");
  EXPECT_EQ(deck.One({"boundary"}), (std::vector<std::string>{"boundary", "f", "f", "p"}));
  EXPECT_EQ(deck.One({"atom_style"})[1], "sphere");
  EXPECT_EQ(deck.One({"read_data"})[1], "bed.data");
  // Disks 1 m long: m = rho pi r^2; the integrator with I = m r^2 / 2.
  EXPECT_EQ(Num(deck.One({"set", "type", "1", "density/disc"})[4]), scene.grains.density);
  EXPECT_EQ(Num(deck.One({"set", "type", "2", "density/disc"})[4]), scene.grains.density);
  EXPECT_EQ(deck.One({"fix", "integrate"}),
            (std::vector<std::string>{"fix", "integrate", "grains", "nve/sphere", "disc"}));
  EXPECT_EQ(deck.One({"fix", "flat"})[3], "enforce2d");
  EXPECT_EQ(Num(deck.One({"timestep"})[1]), SceneTimeStep(scene));
  EXPECT_EQ(Num(deck.One({"timestep"})[1]), 6.2e-5);
  EXPECT_EQ(Num(deck.One({"neighbor"})[1]), model.skin);

  ExpectLaw(deck.One({"pair_coeff", "1", "1"}), 1e5, 1e5, 0.46, scene);
  ExpectLaw(deck.One({"pair_coeff", "1", "2"}), 1e6, 1e6, 0.0, scene);  // the frictionless plate
  const auto walls = deck.One({"fix", "walls"});
  ExpectLaw(walls, 1e5, 1e5, 0.46, scene);
  EXPECT_EQ(walls[3], "wall/gran");
  EXPECT_EQ(Num(After(walls, "xplane")), 0.0);
  EXPECT_EQ(Num(After(walls, "xplane", 2)), scene.container.width);
  const auto floor = deck.One({"fix", "floor"});
  ExpectLaw(floor, 1e5, 1e5, 0.46, scene);
  EXPECT_EQ(Num(After(floor, "yplane")), 0.0);
  EXPECT_EQ(After(floor, "yplane", 2), "NULL");
  const auto gravity = deck.One({"fix", "gravity"});
  EXPECT_EQ(Num(gravity[4]), kGravity);
  EXPECT_EQ(std::vector<std::string>(gravity.begin() + 5, gravity.end()),
            (std::vector<std::string>{"vector", "0", "-1", "0"}));

  // The re-seat and relaxation drag -gamma m v, gamma = bed.drag; off when plowing.
  EXPECT_THAT(deck.One({"variable", "pour_fx"})[3], HasSubstr("-20*mass*vx"));
  EXPECT_EQ(deck.One({"variable", "reseat", "loop"})[3], "33");  // 16129 steps in 500s
  EXPECT_EQ(deck.Find({"run", "500"}).size(), 1u);
  EXPECT_EQ(Num(deck.One({"variable", "plow0"})[3].substr(10)), scene.plate.relax_steps);
  // The plate: frozen disks moved at V along +x, its force the freeze fix's.
  EXPECT_EQ(deck.One({"fix", "hold"})[3], "freeze");
  const auto drive = deck.One({"fix", "drive"});
  EXPECT_EQ(drive[3], "move");
  EXPECT_EQ(drive[4], "linear");
  EXPECT_EQ(Num(drive[5]), scene.plate.speed);
  EXPECT_EQ(Num(drive[6]), 0.0);
  EXPECT_EQ(Num(deck.One({"set", "type", "2", "diameter"})[4]), scene.plate.thickness);

  // Steps: relax, then the plow in runs that end at the snapshots, as furrow takes them.
  const LammpsSchedule s = MakeLammpsSchedule(scene);
  int64_t run_steps = 0;
  for (const auto& r : deck.Find({"run"})) run_steps += int64_t(Num(r[1]));
  EXPECT_EQ(run_steps, 500 + s.relax_steps + s.plow_steps);
  EXPECT_EQ(s.plow_steps, 16130);  // ceil(0.1 m / (0.1 m/s 6.2e-5 s))
  EXPECT_EQ(s.log_every, 16);      // 1 ms / 6.2e-5 s
  EXPECT_EQ(deck.Find({"write_dump"}).size(), s.snapshot_steps.size());
  EXPECT_EQ(s.snapshot_steps.size(), 11u);  // every 1 cm of 10 cm, both ends
  for (size_t n = 0; n < s.snapshot_steps.size(); ++n) {
    const int64_t k = s.snapshot_steps[n];
    EXPECT_TRUE(k % s.log_every == 0 || k == s.plow_steps) << k;
    // The first chunk end at or past n cm of travel.
    EXPECT_GE(k * scene.plate.speed * s.dt + 1e-12, 0.01 * n);
    if (n > 0) {
      EXPECT_LT((k - s.log_every) * scene.plate.speed * s.dt, 0.01 * n);
    }
  }
  EXPECT_THAT(e.deck, HasSubstr("next_relax_row equal v_relax0+16*(floor((step-v_relax0)/16)+1)"));
  EXPECT_THAT(e.deck, HasSubstr("id x y vx vy omegaz radius mass"));

  // Every v_, c_ and f_ the deck uses is defined before it is used.
  std::set<std::string> variables, computes, fixes;
  const std::regex use(R"((?:^|[^A-Za-z0-9_])(v|c|f)_([A-Za-z0-9_]+))");
  for (const auto& c : deck.commands) {
    if (c[0] == "label" || c[0] == "print") continue;
    std::string text;
    for (size_t k = (c[0] == "variable" || c[0] == "compute" || c[0] == "fix") ? 2 : 1;
         k < c.size(); ++k) {
      text += c[k] + " ";
    }
    for (std::sregex_iterator it(text.begin(), text.end(), use), end; it != end; ++it) {
      const std::string kind = (*it)[1], name = (*it)[2];
      const auto& defined = kind == "v" ? variables : kind == "c" ? computes : fixes;
      EXPECT_TRUE(defined.count(name)) << kind << "_" << name << " used before it is defined";
    }
    if (c[0] == "variable") variables.insert(c[1]);
    if (c[0] == "compute") computes.insert(c[1]);
    if (c[0] == "fix") fixes.insert(c[1]);
  }

  // Every command is one LAMMPS knows.
  const std::set<std::string> known = {
      "units",        "dimension",    "boundary",   "atom_style",   "atom_modify", "comm_modify",
      "newton",       "read_data",    "set",        "group",        "timestep",    "neighbor",
      "neigh_modify", "pair_style",   "pair_coeff", "fix",          "unfix",       "compute",
      "variable",     "thermo_style", "thermo",     "print",        "label",       "run",
      "if",           "next",         "jump",       "delete_atoms", "include",     "velocity",
      "write_dump"};
  for (const auto& c : deck.commands) EXPECT_TRUE(known.count(c[0])) << c[0];
}

TEST(LammpsDeck, ThePlateIsTheCapsuleCentreLine) {
  const Scene scene = PaperScene();
  const LammpsExport e = MakeLammpsExport(scene, SmallBed(), {});
  const Deck plate(e.plate_atoms);
  const auto atoms = plate.Find({"create_atoms", "2", "single"});
  ASSERT_EQ(int(atoms.size()), e.plate_discs);
  const PlatePose& p = e.plate;
  EXPECT_EQ(p.lower_x,
            scene.plate.rear_gap + 0.5 * scene.plate.thickness);  // A < 90: lower end rear
  EXPECT_NEAR(p.lower_y, 0.2 - scene.plate.depth + 0.5 * scene.plate.thickness, 1e-15);
  EXPECT_EQ(Num(atoms.front()[3]), p.lower_x);
  EXPECT_EQ(Num(atoms.front()[4]), p.lower_y);
  EXPECT_NEAR(Num(atoms.back()[3]), p.lower_x + p.length * p.ux, 1e-15);
  EXPECT_NEAR(Num(atoms.back()[4]), p.lower_y + p.length * p.uy, 1e-15);
  // Lowest point Z below the surface, highest height_above_surface above it.
  EXPECT_NEAR(Num(atoms.front()[4]) - 0.002, 0.2 - 0.08, 1e-15);
  EXPECT_NEAR(Num(atoms.back()[4]) + 0.002, 0.2 + 0.1, 1e-15);
  for (size_t k = 1; k < atoms.size(); ++k) {
    const double dx = Num(atoms[k][3]) - Num(atoms[k - 1][3]);
    const double dy = Num(atoms[k][4]) - Num(atoms[k - 1][4]);
    EXPECT_LE(std::hypot(dx, dy), 0.25 * scene.plate.thickness + 1e-12);
    EXPECT_NEAR(std::atan2(dy, dx), scene.plate.angle, 1e-9);
  }
  EXPECT_EQ(atoms.front()[5], "0.0");
  EXPECT_EQ(atoms.front()[7], "box");
  // The deck removes the grains the capsule overlaps, as InsertPlate does.
  EXPECT_THAT(e.deck, HasSubstr("<c_props[1]+(0.002)"));
}

TEST(LammpsDeck, ChangesFollowTheScene) {
  const Scene scene =
      PaperScene({"contact.friction=0.3", "contact.restitution=0.8", "contact.tangential_damping=0",
                  "plate.speed=0.2", "plate.friction=0.1", "plate.stiffness_factor=4",
                  "time.dt=3e-5", "contact.tangential_stiffness_ratio=0.5"});
  const LammpsExport e = MakeLammpsExport(scene, SmallBed(), {});
  const Deck deck(e.deck);
  ExpectLaw(deck.One({"pair_coeff", "1", "1"}), 1e5, 5e4, 0.3, scene);
  ExpectLaw(deck.One({"pair_coeff", "1", "2"}), 4e5, 2e5, 0.1, scene);
  EXPECT_EQ(Num(deck.One({"timestep"})[1]), 3e-5);
  EXPECT_EQ(Num(deck.One({"fix", "drive"})[5]), 0.2);
  EXPECT_EQ(MakeLammpsSchedule(scene).plow_steps, int64_t(std::ceil(0.1 / (0.2 * 3e-5))));
}

TEST(LammpsDeck, ReadmeAndExportJsonListEveryParameter) {
  const Scene scene = PaperScene();
  const LammpsExport e = MakeLammpsExport(scene, SmallBed(), {"seed=1"});
  ASSERT_GE(e.parameters.size(), 30u);
  for (const LammpsParameter& p : e.parameters) {
    EXPECT_THAT(e.readme, HasSubstr(p.name));
    EXPECT_FALSE(p.source.empty()) << p.name;
    EXPECT_FALSE(p.unit.empty()) << p.name;
  }
  EXPECT_THAT(e.export_json, HasSubstr("\"format\": \"furrow-lammps-export 1\""));
  EXPECT_THAT(e.export_json, HasSubstr("\"overrides\": [\n    \"seed=1\""));
  EXPECT_EQ(e.scene_text, scene.source_text);
}

}  // namespace
}  // namespace furrow
