#include "ge/core/gripper_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "ge/core/random.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::ThrowsMessage;

// The seven reference grippers (SPEC §4), in name order.
std::vector<std::string> ReferenceGripperFiles() {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(GE_SOURCE_DIR) + "/data/grippers")) {
    files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every field of two parametric designs, exactly.
void ExpectSameDesign(const GripperDesign& a, const GripperDesign& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.jaw.length, b.jaw.length);
  EXPECT_EQ(a.jaw.width, b.jaw.width);
  EXPECT_EQ(a.jaw.depth, b.jaw.depth);
  EXPECT_EQ(a.jaw.chamfer_depth, b.jaw.chamfer_depth);
  EXPECT_EQ(a.jaw.chamfer_angle, b.jaw.chamfer_angle);
  EXPECT_EQ(a.jaw.cutout.type, b.jaw.cutout.type);
  EXPECT_EQ(a.jaw.cutout.depth, b.jaw.cutout.depth);
  EXPECT_EQ(a.jaw.cutout.angle, b.jaw.cutout.angle);
  EXPECT_EQ(a.jaw.cutout.radius, b.jaw.cutout.radius);
  EXPECT_EQ(a.jaw.cutout.position, b.jaw.cutout.position);
  EXPECT_EQ(a.jaw_mesh.has_value(), b.jaw_mesh.has_value());
  EXPECT_EQ(a.tcp_offset, b.tcp_offset);
  EXPECT_EQ(a.max_opening, b.max_opening);
  EXPECT_EQ(a.max_force, b.max_force);
  EXPECT_EQ(a.max_speed, b.max_speed);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.stress_limit, b.stress_limit);
  EXPECT_EQ(a.volume_limit, b.volume_limit);
  EXPECT_EQ(a.base.width, b.base.width);
  EXPECT_EQ(a.base.height, b.base.height);
}

constexpr char kStandard[] = R"(name: standard
jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
friction: 0.4
)";

TEST(GripperFileTest, ReadsMillimetresAsMetres) {
  testing::TempDir dir;
  const GripperDesign g = LoadGripperFile(dir.Write("a.yaml", kStandard));
  EXPECT_EQ(g.name, "standard");
  EXPECT_DOUBLE_EQ(g.jaw.length, 0.1);
  EXPECT_DOUBLE_EQ(g.jaw.width, 0.02);
  EXPECT_DOUBLE_EQ(g.jaw.depth, 0.025);
  EXPECT_DOUBLE_EQ(g.tcp_offset, 0.02);
  EXPECT_DOUBLE_EQ(g.max_opening, 0.1);
  EXPECT_DOUBLE_EQ(g.max_force, 50);
  EXPECT_EQ(g.jaw.cutout.type, CutoutType::kNone);
}

TEST(GripperFileTest, ReadsChamferAndCutout) {
  testing::TempDir dir;
  const GripperDesign f = LoadGripperFile(dir.Write("f.yaml", R"(jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
  chamfer: {depth_mm: 25, angle_deg: 45}
  cutout: {type: prismatic, depth_mm: 10, angle_deg: 120, position_mm: 20}
max_opening_mm: 100
max_force: 50
)"));
  EXPECT_DOUBLE_EQ(f.jaw.chamfer_depth, 0.025);
  EXPECT_NEAR(f.jaw.chamfer_angle, M_PI / 4, 1e-15);
  EXPECT_EQ(f.jaw.cutout.type, CutoutType::kPrismatic);
  EXPECT_NEAR(f.jaw.cutout.angle, 2 * M_PI / 3, 1e-15);
  EXPECT_DOUBLE_EQ(f.jaw.cutout.position, 0.02);
}

// The jaw's limits for its indices: MPa and cm^3 in the file, SI in code; 25 MPa and
// 200 cm^3 unless given; a limit of zero is refused with its line.
TEST(GripperFileTest, ReadsTheStressAndVolumeLimits) {
  testing::TempDir dir;
  const GripperDesign plain = LoadGripperFile(dir.Write("a.yaml", kStandard));
  EXPECT_DOUBLE_EQ(plain.stress_limit, 25e6);
  EXPECT_DOUBLE_EQ(plain.volume_limit, 200e-6);
  const GripperDesign strong = LoadGripperFile(dir.Write(
      "s.yaml", std::string(kStandard) + "stress_limit_mpa: 60\nvolume_limit_cm3: 150\n"));
  EXPECT_DOUBLE_EQ(strong.stress_limit, 60e6);
  EXPECT_DOUBLE_EQ(strong.volume_limit, 150e-6);
  const std::string zero = dir.Write("z.yaml", std::string(kStandard) + "stress_limit_mpa: 0\n");
  EXPECT_THAT([&] { LoadGripperFile(zero); },
              ThrowsMessage<InputError>(
                  HasSubstr("z.yaml:10:19: stress_limit_mpa (0) must be positive (MPa)")));
  const std::string pa = dir.Write("pa.yaml", std::string(kStandard) + "stress_limit: 25e6\n");
  EXPECT_THAT([&] { LoadGripperFile(pa); },
              ThrowsMessage<InputError>(HasSubstr("unknown key stress_limit")));
}

TEST(GripperFileTest, NegativeLengthNamesLineAndKey) {
  testing::TempDir dir;
  std::string text = kStandard;
  text.replace(text.find("length_mm: 100"), 14, "length_mm: -100");
  const std::string path = dir.Write("neg.yaml", text);
  EXPECT_THAT(
      [&] { LoadGripperFile(path); },
      ThrowsMessage<InputError>(HasSubstr("neg.yaml:3:14: jaw.length_mm (-100) must be positive")));
}

TEST(GripperFileTest, KeyTypoIsAnErrorWithASuggestion) {
  testing::TempDir dir;
  std::string text = kStandard;
  text.replace(text.find("max_opening_mm"), 14, "max_openign_mm");
  const std::string path = dir.Write("typo.yaml", text);
  EXPECT_THAT([&] { LoadGripperFile(path); },
              ThrowsMessage<InputError>(HasSubstr(
                  "typo.yaml:7:1: unknown key max_openign_mm (did you mean max_opening_mm?)")));
}

TEST(GripperFileTest, UnknownKeyInsideTheJawIsReportedWithItsPath) {
  testing::TempDir dir;
  std::string text = kStandard;
  text.replace(text.find("  depth_mm: 25"), 14, "  depht_mm: 25");
  const std::string path = dir.Write("typo2.yaml", text);
  EXPECT_THAT([&] { LoadGripperFile(path); },
              ThrowsMessage<InputError>(HasSubstr(
                  "typo2.yaml:5:3: unknown key jaw.depht_mm (did you mean jaw.depth_mm?)")));
}

// A key that is a list (found by the object file's fuzzer: reporting it threw yaml-cpp's
// bad conversion, an internal error) is the user's error, at the key.
TEST(GripperFileTest, AKeyThatIsAListIsAnError) {
  testing::TempDir dir;
  const std::string path = dir.Write("list_key.yaml", std::string(kStandard) + "? [a, b]\n: 1\n");
  EXPECT_THAT([&] { LoadGripperFile(path); },
              ThrowsMessage<InputError>(HasSubstr("list_key.yaml:")));
  EXPECT_THAT([&] { LoadGripperFile(path); },
              ThrowsMessage<InputError>(HasSubstr("key ([a, b]) must be a name")));
}

TEST(GripperFileTest, CutoutDeeperThanTheJawIsRejected) {
  testing::TempDir dir;
  const std::string path = dir.Write("deep.yaml", R"(jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
  cutout: {type: prismatic, depth_mm: 30, angle_deg: 90, position_mm: 50}
max_opening_mm: 100
max_force: 50
)");
  EXPECT_THAT(
      [&] { LoadGripperFile(path); },
      ThrowsMessage<InputError>(AllOf(HasSubstr("deep.yaml:2:3: jaw:"), HasSubstr("depth"))));
}

TEST(GripperFileTest, YamlSyntaxErrorGivesTheLine) {
  testing::TempDir dir;
  const std::string path = dir.Write("syntax.yaml", "jaw:\n  length_mm: [1, 2\nmax_force: 5\n");
  EXPECT_THAT(
      [&] { LoadGripperFile(path); },
      ThrowsMessage<InputError>(AllOf(HasSubstr("syntax.yaml:"), HasSubstr("YAML syntax"))));
}

TEST(GripperDesignProblemTest, EveryReferenceGripperIsADesign) {
  const std::vector<std::string> files = ReferenceGripperFiles();
  ASSERT_EQ(files.size(), 7u);
  for (const std::string& file : files) {
    EXPECT_THAT(GripperDesignProblem(LoadGripperFile(file)), IsEmpty()) << file;
  }
}

// The loader's rules, in the loader's words with SI values: a jaw whose parts do not fit
// together, a field against another field, a field alone.
TEST(GripperDesignProblemTest, NamesTheFieldAndItsValue) {
  const GripperDesign standard =
      LoadGripperFile(std::string(GE_SOURCE_DIR) + "/data/grippers/a_standard.yaml");
  GripperDesign deep = standard;
  deep.jaw.cutout = {CutoutType::kPrismatic, 0.03, M_PI / 2, 0, 0.05};
  EXPECT_EQ(GripperDesignProblem(deep), "jaw: cutout.depth (0.03) must be less than depth (0.025)");
  GripperDesign far = standard;
  far.tcp_offset = 0.12;
  EXPECT_EQ(GripperDesignProblem(far),
            "tcp_offset (0.12) must be zero or more and less than the jaw length");
  GripperDesign weak = standard;
  weak.max_force = -5;
  EXPECT_EQ(GripperDesignProblem(weak), "max_force (-5) must be positive (N)");
  GripperDesign steep = standard;
  steep.jaw.chamfer_depth = 0.01;
  steep.jaw.chamfer_angle = M_PI / 2;
  EXPECT_EQ(GripperDesignProblem(steep),
            "jaw.chamfer.angle_deg (90) must be between 0 and 90 degrees (exclusive)");
}

TEST(GripperFileTextTest, EveryReferenceGripperReadsBackTheSame) {
  testing::TempDir dir;
  for (const std::string& file : ReferenceGripperFiles()) {
    SCOPED_TRACE(file);
    const GripperDesign g = LoadGripperFile(file);
    const std::string text = GripperFileText(g);
    ExpectSameDesign(LoadGripperFile(dir.Write("written.yaml", text)), g);
  }
}

// A search that drives a chamfer's depth to its bound of 0 while its angle stays: the zero
// is written as 0, which the loader takes (it once came out as the denormal -1e-323).
TEST(GripperFileTextTest, AZeroIsWrittenAsZero) {
  testing::TempDir dir;
  GripperDesign g = LoadGripperFile(std::string(GE_SOURCE_DIR) + "/data/grippers/a_standard.yaml");
  g.jaw.chamfer_angle = 20 * M_PI / 180;
  const std::string text = GripperFileText(g);
  EXPECT_THAT(text, HasSubstr("chamfer: {depth_mm: 0, angle_deg: 20}"));
  ExpectSameDesign(LoadGripperFile(dir.Write("zero.yaml", text)), g);
}

// The default volume limit, 200e-6 m^3, is not the double that `200` reads as (200 * 1e-6),
// so it is written as the decimal that reads back to it.
TEST(GripperFileTextTest, WritesMillimetresAndDegrees) {
  const GripperDesign f =
      LoadGripperFile(std::string(GE_SOURCE_DIR) + "/data/grippers/f_chamfered_cutout.yaml");
  EXPECT_EQ(GripperFileText(f), R"(name: f_chamfered_cutout
jaw:
  length_mm: 100
  width_mm: 20
  depth_mm: 25
  chamfer: {depth_mm: 25, angle_deg: 45}
  cutout: {type: prismatic, depth_mm: 10, position_mm: 20, angle_deg: 120}
tcp_offset_mm: 20
max_opening_mm: 100
max_force: 50
max_speed: 0.1
friction: 0.4
stress_limit_mpa: 25
volume_limit_cm3: 200.00000000000003
base: {width_mm: 40, height_mm: 30}
)");
}

// Designs as a search leaves them: any double. Every length reads back exactly (in metres
// where no mm decimal gives it), an angle to within one unit in the last place.
TEST(GripperFileTextTest, ArbitraryValuesReadBackExactlyOrAnAngleOneUlpOff) {
  testing::TempDir dir;
  Rng rng(7, 0);
  int in_metres = 0;
  for (int i = 0; i < 300; ++i) {
    GripperDesign g;
    g.name = "a: b #c";
    g.jaw.length = rng.Uniform(0.06, 0.14);
    g.jaw.width = rng.Uniform(0.01, 0.03);
    g.jaw.depth = rng.Uniform(0.015, 0.04);
    g.jaw.chamfer_depth = rng.Uniform(0, 0.01);
    g.jaw.chamfer_angle = rng.Uniform(0.4, 1.2);
    g.jaw.cutout = {CutoutType::kRound, rng.Uniform(0.002, 0.008), 0, 0.01,
                    rng.Uniform(0.03, 0.05)};
    g.tcp_offset = rng.Uniform(0, 0.05);
    g.max_force = rng.Uniform(20, 80);
    g.friction = rng.Uniform(0.2, 0.8);
    ASSERT_THAT(GripperDesignProblem(g), IsEmpty());
    const std::string text = GripperFileText(g);
    in_metres += text.find("length: ") != std::string::npos;
    GripperDesign back = LoadGripperFile(dir.Write("g.yaml", text));
    EXPECT_LE(std::abs(back.jaw.chamfer_angle - g.jaw.chamfer_angle),
              std::nextafter(g.jaw.chamfer_angle, INFINITY) - g.jaw.chamfer_angle);
    back.jaw.chamfer_angle = g.jaw.chamfer_angle;
    ExpectSameDesign(back, g);
  }
  EXPECT_GT(in_metres, 0);  // the fallback was taken
}

}  // namespace
}  // namespace ge
