#include "optimize_report.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "chart.h"
#include "ge/core/error.h"
#include "ge/metrics/combined_quality.h"
#include "ge/pipeline/optimize.h"
#include "html_report.h"
#include "output.h"
#include "run_report.h"

namespace ge::app {
namespace {

using Json = nlohmann::ordered_json;

// Every record the store holds under key(0), key(1), … in order.
std::vector<Json> StoredRecords(const store::Store& db, std::string (*key)(int)) {
  std::vector<Json> records;
  for (int i = 0;; ++i) {
    const std::optional<std::string> text = db.Meta(key(i));
    if (!text) return records;
    records.push_back(Json::parse(*text));
  }
}

std::string Cell(const Json& x) { return x.is_number() ? CsvNumber(x.get<double>()) : ""; }

// A problem or a missed constraint as one CSV cell.
std::string TextCell(std::string text) {
  std::replace(text.begin(), text.end(), ',', ';');
  return text;
}

std::string SearchCsv(const Json& identity, const std::vector<Json>& candidates) {
  std::string csv = "evaluation";
  for (const Json& p : identity.at("parameters")) csv += "," + p.at("name").get<std::string>();
  csv += ",feasible,objective,Q";
  for (const auto& f : metrics::kQualityIndexFields) csv += std::string(",") + f.name;
  csv += ",best_so_far,why_infeasible\n";
  std::optional<double> best;
  for (const Json& c : candidates) {
    csv += std::to_string(c.at("index").get<int>());
    for (const Json& x : c.at("x")) csv += "," + CsvNumber(x.get<double>());
    const bool feasible = c.at("feasible").get<bool>();
    const double objective = c.at("objective").get<double>();
    if (feasible) best = std::max(best.value_or(objective), objective);
    csv += std::string(",") + (feasible ? "1" : "0") + "," + CsvNumber(objective) + "," +
           Cell(c.at("indices").at("Q"));
    for (const auto& f : metrics::kQualityIndexFields)
      csv += "," + Cell(c.at("indices").at(f.name));
    std::string why = c.at("problem").get<std::string>();
    for (const Json& v : c.at("violated")) why += (why.empty() ? "" : "; ") + v.get<std::string>();
    csv += "," + (best ? CsvNumber(*best) : std::string()) + "," + TextCell(why) + "\n";
  }
  return csv;
}

// The indices of each design (the best first, then the compared grippers), and Q.
std::string CompareCsv(const std::vector<std::pair<std::string, Json>>& rows) {
  std::string csv = "gripper,Q";
  for (const auto& f : metrics::kQualityIndexFields) csv += std::string(",") + f.name;
  csv += "\n";
  for (const auto& [name, indices] : rows) {
    csv += name + "," + Cell(indices.at("Q"));
    for (const auto& f : metrics::kQualityIndexFields) csv += "," + Cell(indices.at(f.name));
    csv += "\n";
  }
  return csv;
}

// A table of bars: a row per design, a column per index as Q weighs it (W and W20 against
// wrench_full, C clipped at 1), each bar its value with the figure beside it.
void DrawComparison(const Json& identity, const std::vector<std::pair<std::string, Json>>& rows,
                    const std::filesystem::path& png) {
  const double wrench_full = identity.at("quality").at("wrench_full").get<double>();
  struct Column {
    const char* key;
    const char* label;
    double full;
  };
  const std::vector<Column> columns = {{"Q", "Q", 1},           {"success", "S", 1},
                                       {"coverage", "C", 1},    {"wrench", "W", wrench_full},
                                       {"robustness", "R", 1},  {"alignment", "A", 1},
                                       {"stress", "stress", 1}, {"volume", "volume", 1}};
  constexpr int kName = 200, kCell = 125, kRow = 30, kTop = 80;
  cv::Mat img(kTop + kRow * static_cast<int>(rows.size()) + 20,
              kName + kCell * static_cast<int>(columns.size()) + 20, CV_8UC3, chart::kWhite);
  chart::DrawTitle(img, "Best design and compared grippers, " +
                            identity.at("task").get<std::string>() + ", same seeds");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    chart::Text(img, columns[c].label, {kName + static_cast<int>(c) * kCell + 4, kTop - 10},
                chart::kBody);
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int y = kTop + static_cast<int>(r) * kRow;
    if (r % 2 == 0) cv::rectangle(img, cv::Rect(0, y, img.cols, kRow), chart::kBand, cv::FILLED);
    chart::Text(img, rows[r].first, {10, y + 20}, chart::kBody);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Json& v = rows[r].second.at(columns[c].key);
      const int x = kName + static_cast<int>(c) * kCell + 4;
      if (!v.is_number()) {
        chart::Text(img, "-", {x, y + 20}, chart::kSmall, chart::Align::kLeft, chart::kMuted);
        continue;
      }
      const double share = std::clamp(v.get<double>() / columns[c].full, 0.0, 1.0);
      const cv::Scalar colour = chart::kPalette[r == 0 ? 1 : 0];
      cv::rectangle(img, cv::Rect(x, y + 6, static_cast<int>(std::lround(60 * share)), kRow - 12),
                    colour, cv::FILLED);
      chart::Text(img, chart::Fixed(v.get<double>(), columns[c].full < 1 ? 3 : 2), {x + 64, y + 20},
                  chart::kSmall);
    }
  }
  chart::SavePng(img, png);
}

// Q per evaluation (infeasible ones as crosses on the axis) and the best so far.
void DrawConvergence(const Json& identity, const std::vector<Json>& candidates,
                     const std::filesystem::path& png) {
  cv::Mat img(540, 960, CV_8UC3, chart::kWhite);
  chart::DrawTitle(img, "Q per evaluation: " + identity.at("task").get<std::string>() + " from " +
                            identity.at("start").get<std::string>());
  const cv::Rect plot(80, 60, 840, 380);
  // The feasible designs' range, so that small gains show; infeasible ones sit on the axis.
  std::optional<double> lo, hi;
  for (const Json& c : candidates) {
    if (!c.at("feasible").get<bool>()) continue;
    const double q = c.at("objective").get<double>();
    lo = std::min(lo.value_or(q), q);
    hi = std::max(hi.value_or(q), q);
  }
  const chart::Axis x_axis =
      chart::FitAxis(0, std::max(1.0, static_cast<double>(candidates.size()) - 1));
  const chart::Axis y_axis = chart::FitAxis(lo.value_or(0), hi.value_or(1));
  chart::DrawYAxis(img, plot, y_axis, "Q (objective)");
  chart::DrawXAxis(img, plot, x_axis, "evaluation");
  std::optional<cv::Point> last_best;
  std::optional<double> best;
  const int r = 4;
  for (const Json& c : candidates) {
    const int x = chart::XOf(plot, x_axis, c.at("index").get<double>());
    const double objective = c.at("objective").get<double>();
    const bool feasible = c.at("feasible").get<bool>();
    if (feasible) {
      chart::DrawMark(img, chart::Mark::kDot,
                      cv::Rect(x - r, chart::YOf(plot, y_axis, objective) - r, 2 * r, 2 * r),
                      chart::kPalette[0]);
      best = std::max(best.value_or(objective), objective);
    } else {
      chart::DrawMark(img, chart::Mark::kCross,
                      cv::Rect(x - r, chart::YOf(plot, y_axis, y_axis.lo) - r, 2 * r, 2 * r),
                      chart::kPalette[3]);
    }
    if (!best) continue;
    const cv::Point at(x, chart::YOf(plot, y_axis, *best));
    if (last_best) {
      cv::line(img, *last_best, cv::Point(at.x, last_best->y), chart::kPalette[1], 2, cv::LINE_AA);
      cv::line(img, cv::Point(at.x, last_best->y), at, chart::kPalette[1], 2, cv::LINE_AA);
    }
    last_best = at;
  }
  chart::Legend(&img, {plot.x, plot.br().y + 62}, plot.width,
                {{chart::Mark::kDot, chart::kPalette[0], "a feasible design's Q"},
                 {chart::Mark::kCross, chart::kPalette[3],
                  "infeasible (invalid, or a constraint missed): on the axis"},
                 {chart::Mark::kBar, chart::kPalette[1], "best so far"}});
  chart::SavePng(img, png);
}

// The page's summary of a search: the best design and the compared grippers as one task's
// rows, their indices the means over the search's seeds.
Json SearchPageTask(const Json& identity, const std::vector<std::pair<std::string, Json>>& rows) {
  constexpr std::pair<const char*, const char*> kColumns[] = {{"S", "success"},
                                                              {"C", "coverage"},
                                                              {"W", "wrench"},
                                                              {"W20", "wrench_top20"},
                                                              {"robustness", "robustness"},
                                                              {"alignment", "alignment"},
                                                              {"stress_index", "stress"},
                                                              {"volume_index", "volume"},
                                                              {"Q", "Q"}};
  Json grippers = Json::array();
  for (const auto& [name, indices] : rows) {
    Json g = {
        {"gripper", name}, {"seeds", identity.at("seeds").size()}, {"counts", Json::object()}};
    for (const auto& [column, index] : kColumns) g[column] = indices.value(index, Json());
    grippers.push_back(g);
  }
  return {{"task", identity.at("task")},
          {"grippers", grippers},
          {"separability", {{"pairs", Json::array()}}}};
}

}  // namespace

bool HoldsSearch(const store::Store& db) { return db.Meta(pipeline::kSearchKey).has_value(); }

void WriteSearchReports(const store::Store& db, const std::filesystem::path& dir) {
  const Json identity = Json::parse(*db.Meta(pipeline::kSearchKey));
  const std::optional<std::string> ended = db.Meta(pipeline::kSearchResultKey);
  const std::vector<Json> candidates = StoredRecords(db, pipeline::CandidateKey);
  const std::vector<Json> compared = StoredRecords(db, pipeline::CompareKey);
  WriteFileAtomically(dir / "optimize.csv", SearchCsv(identity, candidates));
  // A search stopped before its end has no result yet.
  const Json result = ended ? Json::parse(*ended) : Json();
  const Json& best = result.is_null() ? result : result.at("best");
  Json report = {{"search", identity},
                 {"result", result},
                 {"best", best.is_null() ? Json() : candidates.at(best.get<std::size_t>())},
                 {"compared", compared},
                 {"candidates", candidates}};
  std::filesystem::create_directories(dir / "plots");
  DrawConvergence(identity, candidates, dir / "plots" / "convergence.png");
  std::vector<std::pair<std::string, Json>> rows;
  if (!best.is_null()) rows.emplace_back(report["best"].at("name"), report["best"].at("indices"));
  for (const Json& c : compared) rows.emplace_back(c.at("name"), c.at("indices"));
  if (!best.is_null() && !compared.empty()) {
    WriteFileAtomically(dir / "compare.csv", CompareCsv(rows));
    DrawComparison(identity, rows, dir / "plots" / "compare.png");
  }
  WriteHtmlReport(dir, "gripper-eval optimize " + identity.at("task").get<std::string>(),
                  "optimize", Json::array({PageTask(SearchPageTask(identity, rows), {}, db, 0)}),
                  Json::array());
  WriteFileAtomically(dir / "report.json", report.dump(2) + "\n");
}

}  // namespace ge::app
