// Restart files: N steps = N/2 + save + load + N/2, bit for bit; bad files are refused
// with the path and the reason.
#include "engine/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "engine/bed.h"
#include "engine/errors.h"
#include "engine/fnv1a.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("furrow_checkpoint_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

// A plow in progress: the run's pipeline through the relaxation, then the plate moving.
Simulation StartedPlow(const Scene& scene, const PreparedBed& bed) {
  Pipeline pipeline(CompileModel(scene),
                    [&bed](const Model&, const SettleProgress&) { return bed; });
  EXPECT_EQ(pipeline.Run(Phase::kRelax).status, RunStatus::kComplete);
  Simulation sim = std::move(pipeline.simulation());
  sim.StartPlate();
  return sim;
}

void ExpectSameState(const State& a, const State& b) {
  const Grains& ga = a.grains;
  const Grains& gb = b.grains;
  EXPECT_EQ(ga.id, gb.id);
  for (auto member : {&Grains::x, &Grains::y, &Grains::vx, &Grains::vy, &Grains::omega, &Grains::fx,
                      &Grains::fy, &Grains::torque, &Grains::radius, &Grains::inv_mass,
                      &Grains::inv_inertia, &Grains::x_ref, &Grains::y_ref}) {
    EXPECT_EQ(ga.*member, gb.*member);
  }
  EXPECT_EQ(a.pairs.i, b.pairs.i);
  EXPECT_EQ(a.pairs.j, b.pairs.j);
  EXPECT_EQ(a.pairs.xi, b.pairs.xi);
  EXPECT_EQ(a.pairs.fx, b.pairs.fx);
  EXPECT_EQ(a.walls.grain, b.walls.grain);
  EXPECT_EQ(a.walls.xi, b.walls.xi);
  EXPECT_EQ(a.plate_contacts.grain, b.plate_contacts.grain);
  EXPECT_EQ(a.plate_contacts.xi, b.plate_contacts.xi);
  EXPECT_EQ(a.plate.pose.lower_x, b.plate.pose.lower_x);
  EXPECT_EQ(a.plate.displacement, b.plate.displacement);
  EXPECT_EQ(a.plate.fx, b.plate.fx);
  EXPECT_EQ(a.plate.fy, b.plate.fy);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.energy.plate_work, b.energy.plate_work);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.x_build, b.x_build);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(testing::HashState(a), testing::HashState(b));
}

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = testing::SmallBedScene();
    bed_ = PrepareBed(CompileModel(scene_));
    path_ = TempPath(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { std::filesystem::remove(path_); }

  // A valid checkpoint of a plow 100 steps in.
  std::string ValidBytes() {
    Simulation sim = StartedPlow(scene_, bed_);
    for (int step = 0; step < 100; ++step) sim.Step();
    SaveCheckpoint(path_, sim);
    return ReadBytes(path_);
  }

  void ExpectRefused(const std::string& bytes, const std::string& reason) {
    WriteBytes(path_, bytes);
    try {
      LoadCheckpoint(path_, CompileModel(scene_));
      ADD_FAILURE() << "loaded a bad checkpoint; expected: " << reason;
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(path_));
      EXPECT_THAT(error.what(), HasSubstr(reason));
    }
  }

  Scene scene_;
  PreparedBed bed_;
  std::string path_;
};

TEST_F(CheckpointTest, RestartIsBitForBit) {
  const int half = 700;
  Simulation straight = StartedPlow(scene_, bed_);
  Simulation first = StartedPlow(scene_, bed_);
  // Changed settings must travel with the checkpoint too.
  straight.SetFriction(0.3);
  first.SetFriction(0.3);
  for (int step = 0; step < half; ++step) {
    straight.Step();
    first.Step();
  }
  SaveCheckpoint(path_, first);
  Simulation resumed = LoadCheckpoint(path_, CompileModel(scene_));
  ExpectSameState(first.state(), resumed.state());
  for (int step = 0; step < half; ++step) {
    straight.Step();
    resumed.Step();
  }
  ASSERT_FALSE(straight.instability());
  EXPECT_FALSE(resumed.instability());
  ExpectSameState(straight.state(), resumed.state());
  EXPECT_EQ(straight.drag(), resumed.drag());
  EXPECT_GT(straight.state().plate.displacement, 0.005);
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp"));
}

// What a run changes on the way (settling lowers the friction, the pour adds a drag)
// travels with the state; a model of other gravity is another scene.
TEST_F(CheckpointTest, FrictionAndBackgroundDampingTravelGravityMustMatch) {
  Simulation a(CompileModel(scene_), bed_.grains);
  a.SetFriction(0.3);
  a.SetBackgroundDamping(5.0);
  SaveCheckpoint(path_, a);
  const Simulation b = LoadCheckpoint(path_, CompileModel(scene_));
  EXPECT_EQ(b.state().friction, 0.3);
  EXPECT_EQ(b.state().background_damping, 5.0);
  Model lighter = CompileModel(scene_);
  lighter.gravity = 3.0;
  EXPECT_THAT([&] { LoadCheckpoint(path_, lighter); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("gravity")));
}

TEST_F(CheckpointTest, MissingFileIsRefused) {
  try {
    LoadCheckpoint(path_ + ".none", CompileModel(scene_));
    ADD_FAILURE() << "loaded a missing file";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path_ + ".none"));
    EXPECT_THAT(error.what(), HasSubstr("cannot open"));
  }
}

TEST_F(CheckpointTest, ForeignFileIsRefused) {
  ExpectRefused("[scene]\nname = \"not a checkpoint\"\n", "not a furrow checkpoint");
  ExpectRefused("", "not a furrow checkpoint");
}

TEST_F(CheckpointTest, TruncatedFileIsRefusedAtEveryLength) {
  const std::string bytes = ValidBytes();
  ASSERT_GT(bytes.size(), 10000u);
  // Every length inside the header, then a spread of lengths through the payload.
  for (size_t length = 8; length < bytes.size(); length += length < 40 ? 1 : 997) {
    SCOPED_TRACE(length);
    ExpectRefused(bytes.substr(0, length), "truncated");
  }
}

TEST_F(CheckpointTest, CorruptFileIsRefused) {
  std::string bytes = ValidBytes();
  bytes[bytes.size() / 2] ^= 0x10;
  ExpectRefused(bytes, "checksum");
}

TEST_F(CheckpointTest, OtherVersionIsRefused) {
  std::string bytes = ValidBytes();
  bytes[8] = char(kCheckpointVersion + 1);
  ExpectRefused(bytes, "format version " + std::to_string(kCheckpointVersion + 1));
}

TEST_F(CheckpointTest, ForgedLengthIsRefused) {
  std::string bytes = ValidBytes();
  // Header 24 bytes; the payload opens with 16 doubles of model constants, then the
  // length of grains.id. Claim 2^40 ids and give the file a matching hash.
  constexpr size_t kHeader = 24, kIdLength = kHeader + 16 * 8;
  const uint64_t huge = uint64_t(1) << 40;
  std::memcpy(bytes.data() + kIdLength, &huge, sizeof huge);
  const uint64_t hash = Fnv1a64(bytes.substr(kHeader, bytes.size() - kHeader - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &hash, sizeof hash);
  ExpectRefused(bytes, "runs past the end");
}

TEST_F(CheckpointTest, InconsistentStateIsRefused) {
  {
    Simulation sim = StartedPlow(scene_, bed_);
    sim.mutable_state().pairs.j[0] = 1 << 30;
    SaveCheckpoint(path_, sim);
    ExpectRefused(ReadBytes(path_), "pair 0 has grains out of range");
  }
  {
    Simulation sim = StartedPlow(scene_, bed_);
    sim.mutable_state().grains.vx.pop_back();
    SaveCheckpoint(path_, sim);
    ExpectRefused(ReadBytes(path_), "a grain array has");
  }
  {
    Simulation sim = StartedPlow(scene_, bed_);
    sim.mutable_state().walls.wall[0] = -7;
    SaveCheckpoint(path_, sim);
    ExpectRefused(ReadBytes(path_), "the wall list entry 0 is out of range");
  }
}

TEST_F(CheckpointTest, OtherSceneIsRefused) {
  const std::string bytes = ValidBytes();
  WriteBytes(path_, bytes);
  Scene other = scene_;
  other.time.dt = 5e-5;
  try {
    LoadCheckpoint(path_, CompileModel(other));
    ADD_FAILURE() << "loaded a checkpoint of another scene";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path_));
    EXPECT_THAT(error.what(), HasSubstr("another scene: model dt"));
  }
}

TEST_F(CheckpointTest, UnwritablePathIsAnError) {
  const Simulation sim(CompileModel(scene_), bed_.grains);
  const std::string path = path_ + "_no_such_dir/x.ckpt";
  try {
    SaveCheckpoint(path, sim);
    ADD_FAILURE() << "wrote into a missing directory";
  } catch (const IoError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path));
  }
}

}  // namespace
}  // namespace furrow
