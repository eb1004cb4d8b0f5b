#include "study_report.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string_view>
#include <tuple>

#include "ge/core/error.h"
#include "ge/metrics/gripper_metrics.h"
#include "ge/metrics/study_statistics.h"
#include "output.h"
#include "run_report.h"

namespace ge::app {
namespace {

using Json = nlohmann::ordered_json;

constexpr char kSeparabilityDefinition[] =
    "per pair of grippers, |mean_a - mean_b| over the pooled standard deviation "
    "sqrt((sd_a^2 + sd_b^2) / 2), per metric; SCW: the same in (S, C, W) with each "
    "metric scaled to the task's best mean, over the RMS pooled spread; null when the "
    "spread is 0 or a metric is undefined";

// The study as its store's identity names it.
struct StudyLayout {
  Json identity;
  std::vector<std::string> tasks;  // those with runs
  std::vector<std::string> grippers;
  std::vector<std::uint64_t> seeds;
  // A task file over recordings: its name, and the tasks of its recordings that have runs.
  std::vector<std::pair<std::string, std::vector<std::string>>> templates;
  std::vector<Json> failed;  // the tasks whose part was not found: {task, recording, reason}
};

// One complete evaluation of the study, as recomputed from the store.
struct StoredRun {
  RunRow row;
  Json map;         // the task's scanned map, or null
  bool bin{false};  // a bin's run: its seed is a fill
};

// A gripper's runs of one task, over their seeds.
struct GripperResult {
  GripperSummary summary;  // what the plots and the table show
  metrics::SeedStatistics statistics;
  std::vector<std::string> count_names;
  std::optional<double> stress_index, volume_index;  // the gripper's, the same on every seed
};

StudyLayout ReadLayout(const store::Store& db, const std::string& store_path) {
  const std::optional<std::string> held = db.Meta("study");
  if (!held) ThrowInputError({store_path}, "holds no study (was it written by `study`?)");
  StudyLayout layout;
  layout.identity = Json::parse(*held);
  for (const Json& t : layout.identity.at("tasks")) {
    if (t.contains("locate_failure")) {
      layout.failed.push_back({{"task", t.at("name")},
                               {"recording", t.value("recording", "")},
                               {"reason", t.at("locate_failure")}});
      continue;
    }
    if (t.contains("template")) {
      const std::string name = t.at("template");
      if (layout.templates.empty() || layout.templates.back().first != name) {
        layout.templates.push_back({name, {}});
      }
      layout.templates.back().second.push_back(t.at("name"));
    }
    // A bin that picks each of its parts is scored per place from the top (StudyRunInfo).
    const int parts = t.value("bin_targets", 0);
    if (parts == 0) layout.tasks.push_back(t.at("name"));
    for (int k = 1; k <= parts; ++k) {
      layout.tasks.push_back(t.at("name").get<std::string>() + " part " + std::to_string(k));
    }
  }
  for (const Json& g : layout.identity.at("grippers")) layout.grippers.push_back(g.at("name"));
  layout.seeds = layout.identity.at("seeds").get<std::vector<std::uint64_t>>();
  return layout;
}

std::int64_t StageCount(const std::vector<store::StageInfo>& stages, std::string_view name) {
  const store::StageInfo* stage = store::FindStage(stages, name);
  return stage ? stage->count : 0;
}

StoredRun ReadRun(const store::Store& db, const store::RunRecord& record) {
  const std::vector<store::StageInfo> stages = db.Stages(record.id);
  const std::vector<EpisodeRecord> episodes = db.ReadEpisodes(record.id);
  const metrics::GripperMetrics m = metrics::ComputeGripperMetrics(
      episodes, StageCount(stages, "filtered_targets"), StageCount(stages, "filtered_samples"),
      StageCount(stages, store::kCoveredDatabase));
  // The sampler's counts live in the summary; the databases' in their stages.
  const Json summary = Json::parse(record.summary_json);
  return {MakeRunRow(record.info.task_file, record.info.gripper_file, record.info.seed, m,
                     static_cast<std::int64_t>(episodes.size()), summary),
          Json::parse(record.info.settings_json).value("map", Json()), summary.contains("bin")};
}

// The study's complete runs, task by task, gripper by gripper, seed by seed.
std::vector<StoredRun> ReadRuns(const store::Store& db, const StudyLayout& layout) {
  std::map<std::tuple<std::string, std::string, std::uint64_t>, StoredRun> by_key;
  for (const store::RunRecord& record : db.Runs()) {
    if (record.info.kind != "study" || record.status != store::RunStatus::kComplete) continue;
    StoredRun run = ReadRun(db, record);
    by_key.emplace(std::make_tuple(run.row.task, run.row.gripper, run.row.metrics.seed),
                   std::move(run));
  }
  std::vector<StoredRun> runs;
  for (const std::string& task : layout.tasks) {
    for (const std::string& gripper : layout.grippers) {
      for (std::uint64_t seed : layout.seeds) {
        const auto it = by_key.find({task, gripper, seed});
        if (it != by_key.end()) runs.push_back(std::move(it->second));
      }
    }
  }
  return runs;
}

// `rows` holds one gripper's runs of one task, at least one.
GripperResult SummarizeGripper(const std::vector<const RunRow*>& rows) {
  std::vector<metrics::SeedMetrics> repeats;
  std::vector<metrics::SeedResult> seeds;
  for (const RunRow* row : rows) {
    repeats.push_back(row->metrics);
    metrics::SeedResult& seed = seeds.emplace_back();
    seed.metrics = row->metrics;
    for (const auto& [name, value] : row->counts) seed.counts.push_back(static_cast<double>(value));
  }
  GripperResult result;
  result.statistics = metrics::SummarizeSeeds(seeds);
  const metrics::SeedStatistics& s = result.statistics;
  result.summary = {rows.front()->gripper, s.S, s.C, s.W, s.W20, s.Q, std::move(repeats)};
  for (const auto& [name, value] : rows.front()->counts) result.count_names.push_back(name);
  result.stress_index = rows.front()->stress_index;
  result.volume_index = rows.front()->volume_index;
  return result;
}

std::string Cells(const std::optional<metrics::Spread>& s) {
  return s ? CsvNumber(s->mean) + "," + CsvNumber(s->stddev) : ",";
}

std::string MetricsCsvHeader(const GripperResult& g) {
  std::string header = "task,gripper,seeds,S_mean,S_sd,C_mean,C_sd,W_mean,W_sd,W20_mean,W20_sd";
  for (const std::string& name : g.count_names) header += "," + name + "_mean," + name + "_sd";
  return header + ",stress_index,volume_index,robustness_mean,robustness_sd,alignment_mean," +
         "alignment_sd,Q_mean,Q_sd\n";
}

std::string MetricsCsvRow(const std::string& task, const GripperResult& g) {
  const metrics::SeedStatistics& s = g.statistics;
  std::string row = task + "," + g.summary.gripper + "," + std::to_string(s.seeds) + "," +
                    Cells(s.S) + "," + Cells(s.C) + "," + Cells(s.W) + "," + Cells(s.W20);
  for (const metrics::Spread& count : s.counts) {
    row += "," + CsvNumber(count.mean) + "," + CsvNumber(count.stddev);
  }
  return row + "," + CsvCell(g.stress_index) + "," + CsvCell(g.volume_index) + "," + Cells(s.R) +
         "," + Cells(s.A) + "," + Cells(s.Q) + "\n";
}

Json SpreadJson(const std::optional<metrics::Spread>& s) {
  if (!s) return {{"mean", nullptr}, {"sd", nullptr}, {"n", 0}};
  return {{"mean", s->mean}, {"sd", s->stddev}, {"n", s->n}};
}

Json GripperJson(const GripperResult& g) {
  const metrics::SeedStatistics& s = g.statistics;
  Json counts = Json::object();
  for (std::size_t i = 0; i < s.counts.size(); ++i) {
    counts[g.count_names[i]] = {{"mean", s.counts[i].mean}, {"sd", s.counts[i].stddev}};
  }
  return {{"gripper", g.summary.gripper},
          {"seeds", s.seeds},
          {"S", SpreadJson(s.S)},
          {"C", SpreadJson(s.C)},
          {"W", SpreadJson(s.W)},
          {"W20", SpreadJson(s.W20)},
          {"stress_index", JsonOrNull(g.stress_index)},
          {"volume_index", JsonOrNull(g.volume_index)},
          {"robustness", SpreadJson(s.R)},
          {"alignment", SpreadJson(s.A)},
          {"Q", SpreadJson(s.Q)},
          {"counts", counts}};
}

Json TaskJson(const std::string& task, const Json& map,
              const std::vector<GripperResult>& grippers) {
  Json gripper_reports = Json::array();
  std::vector<metrics::SeedStatistics> statistics;
  for (const GripperResult& g : grippers) {
    gripper_reports.push_back(GripperJson(g));
    statistics.push_back(g.statistics);
  }
  Json pairs = Json::array();
  for (const metrics::PairSeparability& p : metrics::Separability(statistics)) {
    pairs.push_back({{"a", grippers[p.a].summary.gripper},
                     {"b", grippers[p.b].summary.gripper},
                     {"S", JsonOrNull(p.S)},
                     {"C", JsonOrNull(p.C)},
                     {"W", JsonOrNull(p.W)},
                     {"SCW", JsonOrNull(p.SCW)}});
  }
  return {{"task", task},
          {"map", map},
          {"grippers", gripper_reports},
          {"separability", {{"definition", kSeparabilityDefinition}, {"pairs", pairs}}}};
}

// The grippers' results over the runs of `tasks` (one task, or a template's recordings),
// in the study's gripper order; those with no run are left out.
std::vector<GripperResult> SummarizeTask(const std::vector<std::string>& tasks,
                                         const StudyLayout& layout,
                                         const std::vector<StoredRun>& runs) {
  std::vector<GripperResult> grippers;
  for (const std::string& gripper : layout.grippers) {
    std::vector<const RunRow*> rows;
    for (const StoredRun& run : runs) {
      if (run.row.gripper == gripper &&
          std::find(tasks.begin(), tasks.end(), run.row.task) != tasks.end()) {
        rows.push_back(&run.row);
      }
    }
    if (!rows.empty()) grippers.push_back(SummarizeGripper(rows));
  }
  return grippers;
}

std::vector<BinPicks> SummarizeBins(const StudyLayout& layout, const std::vector<StoredRun>& runs) {
  std::vector<BinPicks> bins;
  for (const Json& t : layout.identity.at("tasks")) {
    const std::string bin = t.at("name");
    for (const std::string& gripper : layout.grippers) {
      std::map<std::uint64_t, int> picks;  // per fill
      for (const StoredRun& run : runs) {
        const std::string& task = run.row.task;
        if (!run.bin || run.row.gripper != gripper) continue;
        if (task != bin && task.rfind(bin + " part ", 0) != 0) continue;
        picks[run.row.metrics.seed] += run.row.metrics.S.value_or(0) > 0;
      }
      if (picks.empty()) continue;
      std::vector<double> per_fill;
      for (const auto& [fill, picked] : picks) per_fill.push_back(picked);
      const auto picked =
          std::count_if(per_fill.begin(), per_fill.end(), [](double p) { return p > 0; });
      bins.push_back({bin, gripper, per_fill.size(),
                      static_cast<double>(picked) / static_cast<double>(per_fill.size()),
                      metrics::MeanAndSpread(per_fill)});
    }
  }
  return bins;
}

std::string BinsCsv(const std::vector<BinPicks>& bins) {
  std::string csv = "bin,gripper,fills,picked_share,picks_per_fill_mean,picks_per_fill_sd\n";
  for (const BinPicks& b : bins) {
    csv += b.bin + "," + b.gripper + "," + std::to_string(b.fills) + "," +
           CsvNumber(b.picked_share) + "," + CsvNumber(b.per_fill.mean) + "," +
           CsvNumber(b.per_fill.stddev) + "\n";
  }
  return csv;
}

Json BinsJson(const std::vector<BinPicks>& bins) {
  Json out = Json::array();
  for (const BinPicks& b : bins) {
    out.push_back({{"bin", b.bin},
                   {"gripper", b.gripper},
                   {"fills", b.fills},
                   {"picked_share", b.picked_share},
                   {"picks_per_fill", {{"mean", b.per_fill.mean}, {"sd", b.per_fill.stddev}}}});
  }
  return out;
}

// Writes both plots of every task; returns their paths relative to `dir`.
Json WritePlots(const std::vector<TaskSummary>& tasks, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "plots", ec);
  if (ec) ThrowInputError({(dir / "plots").string()}, "cannot be created: " + ec.message());
  Json plots = Json::array();
  for (const TaskSummary& task : tasks) {
    const std::filesystem::path bars = dir / "plots" / (task.task + ".png");
    const std::filesystem::path repeats = dir / "plots" / (task.task + "_repeats.png");
    WriteBarChart(task, bars);
    WriteRepeatsChart(task, repeats);
    plots.push_back(std::filesystem::relative(bars, dir).string());
    plots.push_back(std::filesystem::relative(repeats, dir).string());
  }
  return plots;
}

}  // namespace

StudyReport WriteStudyReports(const store::Store& db, const std::string& store_path,
                              const std::filesystem::path& dir) {
  const StudyLayout layout = ReadLayout(db, store_path);
  const std::vector<StoredRun> runs = ReadRuns(db, layout);
  StudyReport report;
  report.expected =
      static_cast<std::int64_t>(layout.tasks.size() * layout.grippers.size() * layout.seeds.size());
  report.present = static_cast<std::int64_t>(runs.size());
  std::vector<RunRow> rows;
  Json run_reports = Json::array();
  for (const StoredRun& run : runs) {
    rows.push_back(run.row);
    run_reports.push_back(RunJson(run.row));
  }
  std::string metrics_csv;
  Json task_reports = Json::array();
  // Each task's rows, then each template's over its recordings.
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  for (const std::string& task : layout.tasks) groups.push_back({task, {task}});
  groups.insert(groups.end(), layout.templates.begin(), layout.templates.end());
  for (const auto& group : groups) {
    const std::string& name = group.first;
    const std::vector<std::string>& tasks = group.second;
    const std::vector<GripperResult> grippers = SummarizeTask(tasks, layout, runs);
    if (grippers.empty()) continue;
    TaskSummary summary{name, {}};
    const bool recordings = tasks.size() != 1 || tasks.front() != name;
    if (recordings) summary.repeat = layout.seeds.size() == 1 ? "recording" : "run";
    for (const GripperResult& g : grippers) {
      if (metrics_csv.empty()) metrics_csv = MetricsCsvHeader(g);
      metrics_csv += MetricsCsvRow(name, g);
      summary.grippers.push_back(g.summary);
    }
    // The map is the same in every run of the task: the study's identity holds its digest.
    const auto first = std::find_if(runs.begin(), runs.end(),
                                    [&](const StoredRun& run) { return run.row.task == name; });
    Json task_report = TaskJson(name, first != runs.end() ? first->map : Json(), grippers);
    if (recordings) task_report["recordings"] = tasks;
    task_reports.push_back(std::move(task_report));
    report.tasks.push_back(std::move(summary));
  }
  // A failed task's rows: no seed evaluated, every other cell empty.
  if (metrics_csv.empty() && !layout.failed.empty()) metrics_csv = "task,gripper,seeds\n";
  const auto empty_cells = static_cast<std::size_t>(
      std::count(metrics_csv.begin(), metrics_csv.begin() + metrics_csv.find('\n'), ',') - 2);
  for (const Json& f : layout.failed) {
    for (const std::string& gripper : layout.grippers) {
      metrics_csv += f.at("task").get<std::string>() + "," + gripper + ",0" +
                     std::string(empty_cells, ',') + "\n";
    }
    report.failed.push_back({f.at("task"), f.at("reason")});
  }
  const Json plots = WritePlots(report.tasks, dir);
  WriteFileAtomically(dir / "metrics.csv", metrics_csv);
  WriteFileAtomically(dir / "runs.csv", RunsCsv(rows));
  report.bins = SummarizeBins(layout, runs);
  if (!report.bins.empty()) WriteFileAtomically(dir / "bins.csv", BinsCsv(report.bins));
  report.json = {{"study", layout.identity.at("name")},
                 {"evaluations",
                  {{"expected", report.expected},
                   {"present", report.present},
                   {"complete", report.present == report.expected}}},
                 {"identity", layout.identity},
                 {"tasks", task_reports},
                 {"failed_tasks", layout.failed},
                 {"bins", BinsJson(report.bins)},
                 {"runs", run_reports},
                 {"plots", plots}};
  // Last: its presence says the other files are written.
  WriteFileAtomically(dir / "report.json", report.json.dump(2) + "\n");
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
    std::printf("%s (mean ± sd over %ss)\n", task.task.c_str(), task.repeat.c_str());
    std::printf("%-20s %5s %15s %15s %17s %17s %15s\n", "gripper", "seeds", "S", "C", "W", "W20",
                "Q");
    for (const GripperSummary& g : task.grippers) {
      std::printf("%-20s %5zu %15s %15s %17s %17s %15s\n", g.gripper.c_str(), g.repeats.size(),
                  cell(g.S, "%.3f ± %.3f").c_str(), cell(g.C, "%.3f ± %.3f").c_str(),
                  cell(g.W, "%.4f ± %.4f").c_str(), cell(g.W20, "%.4f ± %.4f").c_str(),
                  cell(g.Q, "%.3f ± %.3f").c_str());
    }
  }
  for (const auto& [task, reason] : report.failed) {
    std::printf("%s: not evaluated: %s\n", task.c_str(), reason.c_str());
  }
  for (const BinPicks& b : report.bins) {
    std::printf("%s, %s: a part picked in %.0f %% of %zu fills, %.2f ± %.2f picks per fill\n",
                b.bin.c_str(), b.gripper.c_str(), 100 * b.picked_share, b.fills, b.per_fill.mean,
                b.per_fill.stddev);
  }
}

}  // namespace ge::app
