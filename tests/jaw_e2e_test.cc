// End-to-end: `gripper-eval jaw` writes a gripper's jaw as an STL in mm that reads back as
// the jaw the episodes use, and refuses a bad gripper file without writing anything.

#include <filesystem>
#include <string>

#include "ge/core/gripper.h"
#include "ge/core/gripper_file.h"
#include "ge/core/mesh_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using ::testing::HasSubstr;

TEST(JawCommand, WritesTheCutoutJawInMillimetres) {
  const std::string gripper = std::string(GE_SOURCE_DIR) + "/data/grippers/e_cutout.yaml";
  testing::TempDir dir;
  const std::string stl = dir.Path("e.stl");
  const testing::RunResult run = testing::RunTool("jaw " + gripper + " --stl " + stl);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("one jaw of e_cutout"));
  EXPECT_THAT(run.output, HasSubstr("stress at 50 N on the TCP: "));
  EXPECT_THAT(run.output, HasSubstr("volume of the pair: 93.07 cm^3"));
  const TriangleMesh printed = LoadMesh(stl, {1e-3, HolePolicy::kError}, nullptr);
  const TriangleMesh jaw = JawMesh(LoadGripperFile(gripper));
  EXPECT_EQ(printed.triangles.size(), jaw.triangles.size());
  EXPECT_NEAR(printed.SignedVolume(), jaw.SignedVolume(), 1e-6 * jaw.SignedVolume());
  EXPECT_TRUE(printed.Bounds().isApprox(jaw.Bounds(), 1e-6));
}

TEST(JawCommand, ABadGripperFileExitsTwoAndWritesNothing) {
  testing::TempDir dir;
  const std::string gripper =
      dir.Write("neg.yaml", "name: neg\njaw: {length_mm: -100, width_mm: 25, depth_mm: 5}\n");
  const std::string stl = dir.Path("neg.stl");
  const testing::RunResult run = testing::RunTool("jaw " + gripper + " --stl " + stl);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("neg.yaml:2"));
  EXPECT_THAT(run.output, HasSubstr("length_mm (-100)"));
  EXPECT_FALSE(std::filesystem::exists(stl));
}

}  // namespace
}  // namespace ge
