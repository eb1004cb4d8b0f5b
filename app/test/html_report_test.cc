#include "html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace ge::app {
namespace {

using Json = nlohmann::ordered_json;

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The page around the front end's own sample data (app/report/sample_data.json), with a reason
// that would end a <script> element early if it were not escaped.
TEST(HtmlReportTest, ThePageCarriesItsDataWholeAndEveryScriptInline) {
  const Json sample =
      Json::parse(Read(std::string(GE_SOURCE_DIR) + "/app/report/sample_data.json"));
  Json failed = sample.at("failed_tasks");
  failed.push_back({{"task", "x"}, {"reason", "a name with </script><b> in it"}});
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "ge_html_report_test";
  std::filesystem::create_directories(dir);
  WriteHtmlReport(dir, "study <a> & b", "study", sample.at("tasks"), failed);
  const std::string page = Read(dir / "report.html");
  std::filesystem::remove_all(dir);

  EXPECT_NE(page.find("<title>study &lt;a> &amp; b</title>"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"ge-data\">";
  const std::size_t from = page.find(open) + open.size();
  const std::size_t to = page.find("</script>", from);
  ASSERT_NE(to, std::string::npos);
  const Json data = Json::parse(page.substr(from, to - from));
  EXPECT_EQ(data.at("tasks"), sample.at("tasks"));
  EXPECT_EQ(data.at("failed_tasks"), failed);
  EXPECT_EQ(data.at("verdicts").size(), 10u);
  EXPECT_EQ(data.at("kind"), "study");
  // three.js, its orbit controls and the page's own script, all in the page.
  EXPECT_NE(page.find("REVISION"), std::string::npos);
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  EXPECT_NE(page.find("data-ge-ready"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_GT(page.size(), 800'000u);
}

// report.json's spreads become the page's {mean, sd}; an undefined one and a bare index
// number (the jaw's) are told apart.
TEST(HtmlReportTest, ASummaryBecomesThePagesRows) {
  const Json summary = {{"task", "t"},
                        {"grippers",
                         {{{"gripper", "a"},
                           {"seeds", 2},
                           {"S", {{"mean", 0.5}, {"sd", 0.1}, {"n", 2}}},
                           {"C", {{"mean", nullptr}, {"sd", nullptr}, {"n", 0}}},
                           {"stress_index", 0.9},
                           {"counts", {{"success", {{"mean", 3.5}, {"sd", 0.5}}}}}}}},
                        {"separability", {{"pairs", Json::array()}}}};
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "ge_page_task";
  std::filesystem::create_directories(dir);
  const Json task = PageTask(summary, {}, *store::Store::Open((dir / "s.sqlite").string()), 0);
  std::filesystem::remove_all(dir);
  const Json& g = task.at("grippers").at(0);
  EXPECT_EQ(g.at("name"), "a");
  EXPECT_EQ(g.at("metrics").at("S"), (Json{{"mean", 0.5}, {"sd", 0.1}}));
  EXPECT_TRUE(g.at("metrics").at("C").is_null());
  EXPECT_TRUE(g.at("metrics").at("Q").is_null());
  EXPECT_EQ(g.at("metrics").at("stress_index"), (Json{{"mean", 0.9}, {"sd", 0.0}}));
  EXPECT_EQ(g.at("counts").at("success"), 3.5);
  EXPECT_FALSE(task.contains("views"));  // no runs, no viewer
}

}  // namespace
}  // namespace ge::app
