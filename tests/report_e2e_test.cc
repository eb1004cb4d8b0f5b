// End-to-end: a small study's report.html opened in headless Chromium (its scripts run
// without error and the viewer draws the grasps), and `replay` reproducing stored episodes
// of the three reference scenes.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "temp_files.h"
#include "tool_runner.h"

namespace ge {
namespace {

using testing::ReadFile;
using testing::RunCommand;
using testing::RunTool;
namespace fs = std::filesystem;

constexpr char kChromium[] = "/usr/bin/chromium";
// Headless, with software WebGL (SwiftShader through ANGLE); as root, without the sandbox.
constexpr char kChromiumFlags[] =
    " --headless --no-sandbox --disable-dev-shm-usage --use-angle=swiftshader-webgl "
    "--enable-unsafe-swiftshader ";

// The page's own console messages, which Chromium logs as CONSOLE lines, but for the
// driver's note on reading the canvas back.
std::string ConsoleMessages(const std::string& log) {
  std::string messages;
  std::size_t at = 0;
  while ((at = log.find("CONSOLE", at)) != std::string::npos) {
    const std::size_t end = log.find('\n', at);
    const std::string line = log.substr(at, end - at);
    if (line.find("GPU stall due to ReadPixels") == std::string::npos) messages += line + "\n";
    at = end;
  }
  return messages;
}

// A study of `grippers` on `tasks` (files of data/), one seed, few targets and no perturbed
// copies: the page and the replays, not the metrics, are what is checked.
testing::RunResult SmallStudy(const testing::TempDir& dir, const std::vector<std::string>& grippers,
                              const std::vector<std::string>& tasks) {
  const std::string data = std::string(GE_SOURCE_DIR) + "/data/";
  auto list = [&](const std::vector<std::string>& files) {
    std::string out;
    for (const std::string& f : files) out += (out.empty() ? "" : ", ") + data + f;
    return "[" + out + "]";
  };
  const std::string study = dir.Write(
      "small.yaml", "name: small\ngrippers: " + list(grippers) + "\ntasks: " + list(tasks) +
                        "\nseeds: 1\noverrides: {samples: 15, robustness: 0}\n");
  return RunTool("study " + study + " --quiet --out " + dir.Path("out"));
}

// The page's data, as the report wrote it into its <script id="ge-data">.
nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"ge-data\">";
  const std::size_t from = page.find(open);
  const std::size_t to = page.find("</script>", from);
  if (from == std::string::npos || to == std::string::npos) return nullptr;
  return nlohmann::json::parse(page.substr(from + open.size(), to - from - open.size()));
}

// Whether Chromium starts here at all: the one thing this test may skip over.
bool ChromiumStarts() {
  return fs::exists(kChromium) &&
         RunCommand(std::string(kChromium) + kChromiumFlags + "--dump-dom about:blank").exit_code ==
             0;
}

// The standard jaw on the three reference scenes.
TEST(ReportE2E, ThePageHoldsEachScenesGraspsAndReplaysAndReplayReproducesThem) {
  const testing::TempDir dir;
  const testing::RunResult study = SmallStudy(
      dir, {"grippers/a_standard.yaml"},
      {"tasks/belt_rotorcap.yaml", "tasks/belt_dolt.yaml", "tasks/table_cylinders.yaml"});
  ASSERT_EQ(study.exit_code, 0) << study.output;
  EXPECT_NE(study.output.find("-> " + dir.Path("out/report.html")), std::string::npos);
  const std::string page = ReadFile(dir.Path("out/report.html"));
  const nlohmann::json data = PageData(page);
  ASSERT_TRUE(data.is_object());
  ASSERT_EQ(data["tasks"].size(), 3u);
  for (const nlohmann::json& task : data["tasks"]) {
    SCOPED_TRACE(task["name"].get<std::string>());
    EXPECT_GT(task["scene"]["part"]["triangles"].size(), 30u);
    ASSERT_EQ(task["views"].size(), 1u);
    for (const nlohmann::json& view : task["views"]) {
      const std::size_t grasps = view["grasps"]["id"].size();
      EXPECT_GT(grasps, 0u);
      EXPECT_EQ(view["grasps"]["X_WG"].size(), 7 * grasps);
      EXPECT_EQ(view["grasps"]["verdict"].size(), grasps);
      ASSERT_FALSE(view["replays"].empty());
      for (const nlohmann::json& replay : view["replays"]) {
        EXPECT_TRUE(replay["matches"].get<bool>()) << replay["grasp"];
        const std::size_t bodies = replay["bodies"].size();
        for (const nlohmann::json& frame : replay["frames"]) {
          ASSERT_EQ(frame.size(), 1 + 7 * bodies);
        }
      }
    }
  }
  // Nothing outside the page: no script or style is fetched.
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);

  // `replay` on each scene's run, from the files the study named.
  for (const char* run : {"1", "2", "3"}) {
    const testing::RunResult r = RunTool("replay " + dir.Path("out") + " --run " + run +
                                         " --first 4 --json " + dir.Path("replay.json"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("4 of 4 replays reproduce the stored verdict"), std::string::npos)
        << r.output;
    const nlohmann::json replays = nlohmann::json::parse(ReadFile(dir.Path("replay.json")));
    ASSERT_EQ(replays.size(), 4u);
    for (const nlohmann::json& replay : replays) EXPECT_TRUE(replay["matches"].get<bool>());
  }
  const testing::RunResult missing = RunTool("replay " + dir.Path("out") + " --run 99 --first 1");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("holds no run 99"), std::string::npos) << missing.output;
}

TEST(ReportE2E, ThePageRunsInChromiumAndTheViewerDrawsTheGrasps) {
  if (!ChromiumStarts()) GTEST_SKIP() << kChromium << " does not start here: the page is untested";
  const testing::TempDir dir;
  const testing::RunResult study = SmallStudy(
      dir, {"grippers/a_standard.yaml", "grippers/e_cutout.yaml"}, {"tasks/table_cylinders.yaml"});
  ASSERT_EQ(study.exit_code, 0) << study.output;
  const std::string url = "file://" + dir.Path("out/report.html");
  const testing::RunResult dom =
      RunCommand(std::string(kChromium) + kChromiumFlags + "--enable-logging=stderr --v=0 " +
                 "--dump-dom '" + url + "#view=0/0'");
  ASSERT_EQ(dom.exit_code, 0) << dom.output;
  EXPECT_NE(dom.output.find("data-ge-ready=\"1\""), std::string::npos)
      << dom.output.substr(0, 4000);
  EXPECT_NE(dom.output.find("data-ge-errors=\"0\""), std::string::npos);
  EXPECT_NE(dom.output.find("data-ge-webgl=\"1\""), std::string::npos);
  EXPECT_EQ(ConsoleMessages(dom.output), "");

  const std::string png = dir.Path("viewer.png");
  const testing::RunResult shot =
      RunCommand(std::string(kChromium) + kChromiumFlags +
                 "--window-size=1400,1000 --screenshot=" + png + " '" + url + "#replay=0/0/0'");
  ASSERT_EQ(shot.exit_code, 0) << shot.output;
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << shot.output;
  cv::Scalar mean, spread;
  cv::meanStdDev(image, mean, spread);
  EXPECT_GT(spread[0] + spread[1] + spread[2], 30) << "a blank screenshot";
  // The viewer's successes are green (#2ca02c): some grasp glyphs were drawn.
  cv::Mat green;
  cv::inRange(image, cv::Scalar(24, 140, 24), cv::Scalar(64, 180, 64), green);
  EXPECT_GT(cv::countNonZero(green), 30) << "no success glyph in " << png;
}

}  // namespace
}  // namespace ge
