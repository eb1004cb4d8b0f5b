// End-to-end: `gripper-eval jaw` writes a gripper's jaw as an STL in mm that reads back as
// the jaw the episodes use, and refuses a bad gripper file without writing anything.

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <utility>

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

// The picture is drawn from the same mesh: the chamfered jaw's side view is narrower at the
// tip than at the base, the plain jaw's is not.
TEST(JawCommand, DrawsTheJawInFourViews) {
  testing::TempDir dir;
  const auto side_widths = [&](const std::string& name) {
    const std::string png = dir.Path(name + ".png");
    const testing::RunResult run = testing::RunTool(
        "jaw " + std::string(GE_SOURCE_DIR) + "/data/grippers/" + name + ".yaml --png " + png);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    const cv::Mat img = cv::imread(png);
    EXPECT_EQ(img.cols, 1200);
    // The side view's first quarter, just under the tip and just over the base.
    const auto inked = [&](int y) {
      int n = 0;
      for (int x = 0; x < img.cols / 4; ++x)
        n += img.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255);
      return n;
    };
    return std::pair<int, int>(inked(130), inked(320));
  };
  const auto [chamfered_tip, chamfered_base] = side_widths("b_chamfered");
  const auto [plain_tip, plain_base] = side_widths("a_standard");
  EXPECT_GT(plain_base, 20);
  EXPECT_NEAR(plain_tip, plain_base, 3);
  EXPECT_LT(chamfered_tip, chamfered_base * 3 / 4);
  // Neither output named: nothing to do, and said so.
  const testing::RunResult none =
      testing::RunTool("jaw " + std::string(GE_SOURCE_DIR) + "/data/grippers/a_standard.yaml");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_THAT(none.output, HasSubstr("give --stl OUT.stl, --png OUT.png or both"));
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
