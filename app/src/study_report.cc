#include "study_report.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ge/core/error.h"
#include "ge/metrics/gripper_metrics.h"
#include "output.h"

namespace ge::app {
namespace {

using Json = nlohmann::ordered_json;

// One complete evaluation, as recomputed from the store.
struct RunResult {
  std::string task;
  std::string gripper;
  std::uint64_t seed{0};
  metrics::GripperMetrics metrics;
  std::vector<std::pair<std::string, double>> counts;  // in column order
  Json map;                                            // the task's scanned map, or null
};

std::int64_t StageCount(const std::vector<store::StageInfo>& stages, const std::string& name) {
  const store::StageInfo* stage = store::FindStage(stages, name);
  return stage ? stage->count : 0;
}

RunResult ReadRun(const store::Store& db, const store::RunRecord& record) {
  RunResult r;
  r.task = record.info.task_file;
  r.gripper = record.info.gripper_file;
  r.seed = record.info.seed;
  r.map = Json::parse(record.info.settings_json).value("map", Json());
  const std::vector<store::StageInfo> stages = db.Stages(record.id);
  const std::vector<EpisodeRecord> episodes = db.ReadEpisodes(record.id);
  r.metrics = metrics::ComputeGripperMetrics(episodes, StageCount(stages, "filtered_targets"),
                                             StageCount(stages, "filtered_samples"));
  // The sampler's counts live in the summary; the databases' in their stages.
  const Json summary = Json::parse(record.summary_json);
  for (const auto& [name, value] : summary.at("counts").items()) {
    if (value.is_number()) r.counts.emplace_back(name, value.get<double>());
  }
  const metrics::MetricCounts& c = r.metrics.counts;
  r.counts.emplace_back("episodes", static_cast<double>(episodes.size()));
  r.counts.emplace_back("success", c.num_success);
  r.counts.emplace_back("interference", c.num_interference);
  r.counts.emplace_back("failure", c.num_failure);
  r.counts.emplace_back("unstable", c.num_unstable);
  for (FailureReason reason : kAllFailureReasons) {
    // The failure reasons proper: kNone and kUnstable are counted as outcomes above.
    if (reason == FailureReason::kNone || reason == FailureReason::kUnstable) continue;
    const auto it = c.by_reason.find(reason);
    r.counts.emplace_back(std::string(ToString(reason)),
                          it != c.by_reason.end() ? static_cast<double>(it->second) : 0.0);
  }
  return r;
}

std::optional<metrics::Spread> SpreadOf(const std::vector<std::optional<double>>& values) {
  std::vector<double> defined;
  for (const auto& v : values) {
    if (v) defined.push_back(*v);
  }
  if (defined.empty()) return std::nullopt;
  return metrics::MeanAndSpread(defined);
}

std::string Number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

std::string Cells(const std::optional<metrics::Spread>& s) {
  return s ? Number(s->mean) + "," + Number(s->stddev) : ",";
}

Json SpreadJson(const std::optional<metrics::Spread>& s) {
  if (!s) return {{"mean", nullptr}, {"sd", nullptr}, {"n", 0}};
  return {{"mean", s->mean}, {"sd", s->stddev}, {"n", s->n}};
}

Json Optional(const std::optional<double>& x) { return x ? Json(*x) : Json(nullptr); }

// Distance between two grippers' means over their pooled spread: per metric, and in
// (S, C, W) with each metric scaled to the task's best mean.
Json Separability(const TaskSummary& task) {
  using Member = std::optional<metrics::Spread> GripperSummary::*;
  const Member members[] = {&GripperSummary::S, &GripperSummary::C, &GripperSummary::W};
  const char* names[] = {"S", "C", "W"};
  double best[3] = {0, 0, 0};
  for (const GripperSummary& g : task.grippers) {
    for (int m = 0; m < 3; ++m) {
      if (g.*members[m]) best[m] = std::max(best[m], (g.*members[m])->mean);
    }
  }
  Json pairs = Json::array();
  for (std::size_t a = 0; a < task.grippers.size(); ++a) {
    for (std::size_t b = a + 1; b < task.grippers.size(); ++b) {
      Json pair = {{"a", task.grippers[a].gripper}, {"b", task.grippers[b].gripper}};
      double distance_sq = 0, variance = 0;
      int dims = 0;
      for (int m = 0; m < 3; ++m) {
        const auto& x = task.grippers[a].*members[m];
        const auto& y = task.grippers[b].*members[m];
        if (!x || !y) {
          pair[names[m]] = nullptr;
          continue;
        }
        const double pooled = std::sqrt((x->stddev * x->stddev + y->stddev * y->stddev) / 2);
        const double gap = std::abs(x->mean - y->mean);
        pair[names[m]] = pooled > 0 ? Json(gap / pooled) : Json(nullptr);
        if (best[m] > 0) {
          distance_sq += gap * gap / (best[m] * best[m]);
          variance += pooled * pooled / (best[m] * best[m]);
          ++dims;
        }
      }
      pair["SCW"] = dims > 0 && variance > 0 ? Json(std::sqrt(distance_sq / (variance / dims)))
                                             : Json(nullptr);
      pairs.push_back(pair);
    }
  }
  return pairs;
}

}  // namespace

StudyReport WriteStudyReports(const store::Store& db, const std::string& store_path,
                              const std::filesystem::path& dir) {
  const std::optional<std::string> held = db.Meta("study");
  if (!held) ThrowInputError({store_path}, "holds no study (was it written by `study`?)");
  const Json identity = Json::parse(*held);
  std::vector<std::string> tasks, grippers;
  for (const Json& t : identity.at("tasks")) tasks.push_back(t.at("name"));
  for (const Json& g : identity.at("grippers")) grippers.push_back(g.at("name"));
  const std::vector<std::uint64_t> seeds = identity.at("seeds");

  std::map<std::tuple<std::string, std::string, std::uint64_t>, RunResult> runs;
  for (const store::RunRecord& record : db.Runs()) {
    if (record.info.kind != "study" || record.status != store::RunStatus::kComplete) continue;
    RunResult r = ReadRun(db, record);
    runs.emplace(std::make_tuple(r.task, r.gripper, r.seed), std::move(r));
  }

  StudyReport report;
  report.expected = static_cast<std::int64_t>(tasks.size() * grippers.size() * seeds.size());
  std::string metrics_csv, runs_csv;
  Json task_reports = Json::array();
  Json run_reports = Json::array();
  for (const std::string& task : tasks) {
    TaskSummary summary{task, {}};
    Json gripper_reports = Json::array();
    Json map;  // the same in every run of the task: the study's identity holds its digest
    for (const std::string& gripper : grippers) {
      GripperSummary g{gripper, {}, {}, {}, {}, {}};
      std::vector<std::optional<double>> s, c, w, w20;
      std::vector<std::pair<std::string, std::vector<double>>> counts;
      for (std::uint64_t seed : seeds) {
        const auto it = runs.find({task, gripper, seed});
        if (it == runs.end()) continue;
        const RunResult& r = it->second;
        map = r.map;
        const metrics::GripperMetrics& m = r.metrics;
        g.repeats.push_back({seed, m.success_ratio, m.coverage, m.wrench, m.wrench_top20});
        s.push_back(m.success_ratio);
        c.push_back(m.coverage);
        w.push_back(m.wrench);
        w20.push_back(m.wrench_top20);
        if (counts.empty()) {
          for (const auto& [name, value] : r.counts) counts.push_back({name, {}});
        }
        for (std::size_t i = 0; i < r.counts.size(); ++i)
          counts[i].second.push_back(r.counts[i].second);

        if (runs_csv.empty()) {
          runs_csv = "task,gripper,seed,S,C,W,W20";
          for (const auto& [name, value] : r.counts) runs_csv += "," + name;
          runs_csv += "\n";
        }
        auto cell = [](const std::optional<double>& x) { return x ? Number(*x) : std::string(); };
        runs_csv += task + "," + gripper + "," + std::to_string(seed) + "," +
                    cell(m.success_ratio) + "," + cell(m.coverage) + "," + cell(m.wrench) + "," +
                    cell(m.wrench_top20);
        Json run_counts = Json::object();
        for (const auto& [name, value] : r.counts) {
          runs_csv += "," + Number(value);
          run_counts[name] = value;
        }
        runs_csv += "\n";
        run_reports.push_back({{"task", task},
                               {"gripper", gripper},
                               {"seed", seed},
                               {"S", Optional(m.success_ratio)},
                               {"C", Optional(m.coverage)},
                               {"W", Optional(m.wrench)},
                               {"W20", Optional(m.wrench_top20)},
                               {"counts", run_counts}});
        ++report.present;
      }
      g.S = SpreadOf(s);
      g.C = SpreadOf(c);
      g.W = SpreadOf(w);
      g.W20 = SpreadOf(w20);
      if (g.repeats.empty()) continue;  // none of its evaluations is in the store

      if (metrics_csv.empty()) {
        metrics_csv = "task,gripper,seeds,S_mean,S_sd,C_mean,C_sd,W_mean,W_sd,W20_mean,W20_sd";
        for (const auto& [name, values] : counts)
          metrics_csv += "," + name + "_mean," + name + "_sd";
        metrics_csv += "\n";
      }
      metrics_csv += task + "," + gripper + "," + std::to_string(g.repeats.size()) + "," +
                     Cells(g.S) + "," + Cells(g.C) + "," + Cells(g.W) + "," + Cells(g.W20);
      Json count_report = Json::object();
      for (const auto& [name, values] : counts) {
        const metrics::Spread spread = metrics::MeanAndSpread(values);
        metrics_csv += "," + Number(spread.mean) + "," + Number(spread.stddev);
        count_report[name] = {{"mean", spread.mean}, {"sd", spread.stddev}};
      }
      metrics_csv += "\n";
      gripper_reports.push_back({{"gripper", gripper},
                                 {"seeds", g.repeats.size()},
                                 {"S", SpreadJson(g.S)},
                                 {"C", SpreadJson(g.C)},
                                 {"W", SpreadJson(g.W)},
                                 {"W20", SpreadJson(g.W20)},
                                 {"counts", count_report}});
      summary.grippers.push_back(std::move(g));
    }
    if (summary.grippers.empty()) continue;
    task_reports.push_back(
        {{"task", task},
         {"map", map},
         {"grippers", gripper_reports},
         {"separability",
          {{"definition",
            "per pair of grippers, |mean_a - mean_b| over the pooled standard deviation "
            "sqrt((sd_a^2 + sd_b^2) / 2), per metric; SCW: the same in (S, C, W) with each "
            "metric scaled to the task's best mean, over the RMS pooled spread; null when the "
            "spread is 0 or a metric is undefined"},
           {"pairs", Separability(summary)}}}});
    report.tasks.push_back(std::move(summary));
  }

  std::error_code ec;
  std::filesystem::create_directories(dir / "plots", ec);
  if (ec) ThrowInputError({(dir / "plots").string()}, "cannot be created: " + ec.message());
  Json plots = Json::array();
  for (const TaskSummary& task : report.tasks) {
    const std::filesystem::path bars = dir / "plots" / (task.task + ".png");
    const std::filesystem::path repeats = dir / "plots" / (task.task + "_repeats.png");
    WriteBarChart(task, bars);
    WriteRepeatsChart(task, repeats);
    plots.push_back(std::filesystem::relative(bars, dir).string());
    plots.push_back(std::filesystem::relative(repeats, dir).string());
  }
  WriteFileAtomically(dir / "metrics.csv", metrics_csv);
  WriteFileAtomically(dir / "runs.csv", runs_csv);
  const Json out = {{"study", identity.at("name")},
                    {"evaluations",
                     {{"expected", report.expected},
                      {"present", report.present},
                      {"complete", report.present == report.expected}}},
                    {"identity", identity},
                    {"tasks", task_reports},
                    {"runs", run_reports},
                    {"plots", plots}};
  // Last: its presence says the other files are written.
  WriteFileAtomically(dir / "report.json", out.dump(2) + "\n");
  return report;
}

void PrintStudyTable(const StudyReport& report) {
  auto cell = [](const std::optional<metrics::Spread>& s, const char* format) {
    if (!s) return std::string("-");
    char text[48];
    std::snprintf(text, sizeof text, format, s->mean, s->stddev);
    return std::string(text);
  };
  for (const TaskSummary& task : report.tasks) {
    std::printf("%s (mean ± sd over seeds)\n", task.task.c_str());
    std::printf("%-20s %5s %15s %15s %17s %17s\n", "gripper", "seeds", "S", "C", "W", "W20");
    for (const GripperSummary& g : task.grippers) {
      std::printf("%-20s %5zu %15s %15s %17s %17s\n", g.gripper.c_str(), g.repeats.size(),
                  cell(g.S, "%.3f ± %.3f").c_str(), cell(g.C, "%.3f ± %.3f").c_str(),
                  cell(g.W, "%.4f ± %.4f").c_str(), cell(g.W20, "%.4f ± %.4f").c_str());
    }
  }
}

}  // namespace ge::app
