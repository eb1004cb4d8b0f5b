#include "ge/core/gripper_file.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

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

}  // namespace
}  // namespace ge
