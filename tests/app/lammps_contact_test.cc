// The contact law of the exported deck is furrow's: forces LAMMPS computed with the pair_coeff
// and fix wall/gran lines export-lammps writes (recorded once in
// tests/data/lammps/contact_probe/, see in.probe there), against furrow's own contact law
// (engine/contact_law.h) on the same grains. `run 0` in LAMMPS grows no tangential spring, so
// the comparison is at zero spring elongation: normal spring, normal dashpot with m_eff (the
// reduced mass, a grain's mass at a wall or at the frozen plate), tangential dashpot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "app/lammps_deck.h"
#include "app/scene_file.h"
#include "engine/contact_law.h"
#include "engine/model.h"

namespace furrow {
namespace {

const std::string kProbe = std::string(FURROW_TEST_DATA) + "/lammps/contact_probe";

struct Atom {
  int type = 0;
  double mass = 0, radius = 0, x = 0, y = 0, vx = 0, vy = 0, omega = 0, fx = 0, fy = 0, tq = 0;
};

std::map<int, Atom> ReadProbe() {
  std::ifstream in(kProbe + "/forces.dump");
  std::map<int, Atom> atoms;
  std::string line;
  bool in_atoms = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      EXPECT_EQ(line, "ITEM: ATOMS id type mass radius x y vx vy omegaz fx fy tqz");
      in_atoms = true;
      continue;
    }
    if (!in_atoms) continue;
    std::istringstream row(line);
    int id;
    Atom a;
    row >> id >> a.type >> a.mass >> a.radius >> a.x >> a.y >> a.vx >> a.vy >> a.omega >> a.fx >>
        a.fy >> a.tq;
    atoms[id] = a;
  }
  return atoms;
}

struct Force {
  double fx = 0, fy = 0, torque = 0, overlap = 0;
};

// Grain g against a body touching it along n (from g's centre to the contact), whose surface
// moves at (bvx, bvy), as forces.cc's BoundaryContact evaluates it, with no spring history.
Force Boundary(const ContactLawParams& law, double damping, const Atom& g, double nx, double ny,
               double overlap, double bvx, double bvy) {
  const double dvx = bvx - g.vx, dvy = bvy - g.vy;
  const double approach = -(dvx * nx + dvy * ny);
  const double slip = (-dvx * ny + dvy * nx) - g.omega * g.radius;
  double xi = 0.0, s = 0.0;
  const double fn = LinearContactForce(law, damping, overlap, approach, slip, 0.0, xi, s);
  return {-fn * nx - s * ny, -fn * ny + s * nx, g.radius * s, overlap};
}

void ExpectSame(const Atom& lammps, const Force& furrow, const char* what, bool pair = false) {
  const double scale = std::hypot(furrow.fx, furrow.fy);
  ASSERT_GT(scale, 0.1) << what;
  EXPECT_NEAR(lammps.fx, furrow.fx, 1e-12 * scale) << what;
  EXPECT_NEAR(lammps.fy, furrow.fy, 1e-12 * scale) << what;
  // LAMMPS's pair granular puts the tangential force of a pair at r - delta / 2 from the
  // centre, furrow at r: the torques differ by that factor (docs/VALIDATION.md). At a wall
  // both use r.
  const double arm = pair ? (lammps.radius - 0.5 * furrow.overlap) / lammps.radius : 1.0;
  EXPECT_NEAR(lammps.tq, furrow.torque * arm, 1e-12 * std::abs(furrow.torque) + 1e-18) << what;
}

TEST(LammpsContactLaw, ProbeForcesAreFurrowsLaw) {
  SceneLoad load = LoadSceneFile(std::string(FURROW_SOURCE_DIR) + "/scenes/paper/A60_V0.10.toml");
  ASSERT_TRUE(load.scene);
  const Scene& scene = *load.scene;
  const Model model = CompileModel(scene);
  // The probe's deck holds the lines this export writes: the coefficients are the ones tested.
  std::ifstream deck_in(kProbe + "/in.probe");
  std::stringstream deck;
  deck << deck_in.rdbuf();
  const std::string exported = MakeLammpsExport(scene, {}, {}).deck;
  for (const char* head : {"pair_coeff      1 1 ", "pair_coeff      1 2 ", "fix             walls ",
                           "fix             floor "}) {
    const size_t at = exported.find(head);
    ASSERT_NE(at, std::string::npos) << head;
    const std::string line = exported.substr(at, exported.find('\n', at) - at);
    EXPECT_NE(deck.str().find(line), std::string::npos) << line;
  }

  const std::map<int, Atom> atoms = ReadProbe();
  ASSERT_EQ(atoms.size(), 7u);
  for (const auto& [id, a] : atoms) {
    EXPECT_NEAR(a.mass, scene.grains.density * M_PI * a.radius * a.radius, 1e-16) << id;
  }
  const ContactLawParams law = MakeContactLaw(
      model.contact.kn, model.contact.ks, scene.contact.friction, model.contact.tangential_damping);
  const ContactLawParams plate_law = MakeContactLaw(
      model.plate.kn, model.plate.ks, model.plate.friction, model.contact.tangential_damping);

  // Grains 1 and 2: a pair, as PairBlock evaluates it (n from 1 to 2).
  {
    const Atom& a = atoms.at(1);
    const Atom& b = atoms.at(2);
    const double dx = b.x - a.x, dy = b.y - a.y, dist = std::hypot(dx, dy);
    const double nx = dx / dist, ny = dy / dist;
    const double m_eff = a.mass * b.mass / (a.mass + b.mass);
    const double c = NormalDamping(model.contact.beta, m_eff, model.contact.kn);
    // Slip: the relative surface velocity along t, both spins included (PairBlock's bspin).
    const double dvx = b.vx - a.vx, dvy = b.vy - a.vy;
    const double slip = (-dvx * ny + dvy * nx) - (a.omega * a.radius + b.omega * b.radius);
    const double overlap = a.radius + b.radius - dist;
    double xi = 0.0, s = 0.0;
    const double fn = LinearContactForce(law, c, overlap, -(dvx * nx + dvy * ny), slip, 0.0, xi, s);
    const Force fa = {-fn * nx - s * ny, -fn * ny + s * nx, a.radius * s, overlap};
    ExpectSame(a, fa, "grain 1 of the pair", true);
    ExpectSame(b, {-fa.fx, -fa.fy, b.radius * s, fa.overlap}, "grain 2 of the pair", true);
  }
  // Grains 3, 4, 5 on the left wall, the right wall and the floor.
  {
    const Atom& g = atoms.at(3);
    ExpectSame(g,
               Boundary(law, NormalDamping(model.contact.beta, g.mass, model.contact.kn), g, -1, 0,
                        g.radius - g.x, 0, 0),
               "left wall");
  }
  {
    const Atom& g = atoms.at(4);
    ExpectSame(g,
               Boundary(law, NormalDamping(model.contact.beta, g.mass, model.contact.kn), g, 1, 0,
                        g.radius - (scene.container.width - g.x), 0, 0),
               "right wall");
  }
  {
    const Atom& g = atoms.at(5);
    ExpectSame(g,
               Boundary(law, NormalDamping(model.contact.beta, g.mass, model.contact.kn), g, 0, -1,
                        g.radius - g.y, 0, 0),
               "floor");
  }
  // Grain 6 right above one frozen plate disk moving at 0.1 m/s: the plate's stiffness,
  // m_eff = the grain's mass (fix freeze), frictionless.
  {
    const Atom& g = atoms.at(6);
    const Atom& disk = atoms.at(7);
    const double a = 0.5 * scene.plate.thickness;
    EXPECT_EQ(disk.radius, a);
    ExpectSame(g,
               Boundary(plate_law, NormalDamping(model.contact.beta, g.mass, model.plate.kn), g, 0,
                        -1, g.radius + a - (g.y - disk.y), disk.vx, disk.vy),
               "plate");
    EXPECT_EQ(g.fx, 0.0);  // frictionless, although the plate slides under the grain
  }
}

}  // namespace
}  // namespace furrow
