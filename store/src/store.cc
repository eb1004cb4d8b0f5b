#include "ge/store/store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include "ge/core/error.h"

namespace ge::store {
namespace {

// "GEva" in ASCII, in the header at byte 68, so a foreign file is recognised before any read
// of its tables.
constexpr int kApplicationId = 0x47457661;
// Bump on any schema change: files of another version are rejected, not misread.
constexpr int kSchemaVersion = 5;
// Version 3 lacks the episodes' end poses and the perturbed copies, version 4 the episodes'
// notes and approaches: a writer adds them.
constexpr int kOldestUpgradable = 3;
// A writer holds the lock for one stage (tens of ms). Dozens of parallel evaluations on one
// file can queue for seconds, and failing a study over contention is worse than waiting.
constexpr int kBusyTimeoutMs = 60'000;

constexpr char kNow[] = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

// The per-grasp REAL columns, in the order ToValues() produces them.
constexpr char kGraspValueColumns[] =
    "p1_x, p1_y, p1_z, n1_x, n1_y, n1_z, p2_x, p2_y, p2_z, n2_x, n2_y, n2_z, width, "
    "t_x, t_y, t_z, q_w, q_x, q_y, q_z";
constexpr int kNumGraspValues = 20;

// An episode's columns after its key, in the order BindEpisode() binds them. The end pose
// is NULL for a target that was never simulated, the note when nothing ended it early, the
// approach (7 doubles a pose: t, then q) when it came straight.
constexpr char kEpisodeColumns[] =
    "outcome, reason, epsilon, interference, slip, end_t_x, end_t_y, end_t_z, end_q_w, "
    "end_q_x, end_q_y, end_q_z, note, approach";
constexpr int kNumEpisodeColumns = 14;
using GraspValues = std::array<double, kNumGraspValues>;

GraspValues ToValues(const GraspRecord& g) {
  GE_DEMAND(g.X_OG.linear().isUnitary(1e-6));
  // q and -q are the same rotation; w >= 0 makes the stored row unique.
  Eigen::Quaterniond q(g.X_OG.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  const Eigen::Vector3d& t = g.X_OG.translation();
  return {g.p_O1.x(), g.p_O1.y(), g.p_O1.z(), g.n_O1.x(), g.n_O1.y(), g.n_O1.z(), g.p_O2.x(),
          g.p_O2.y(), g.p_O2.z(), g.n_O2.x(), g.n_O2.y(), g.n_O2.z(), g.width,    t.x(),
          t.y(),      t.z(),      q.w(),      q.x(),      q.y(),      q.z()};
}

GraspRecord FromValues(std::int64_t id, const GraspValues& v) {
  GraspRecord g;
  g.id = id;
  g.p_O1 = {v[0], v[1], v[2]};
  g.n_O1 = {v[3], v[4], v[5]};
  g.p_O2 = {v[6], v[7], v[8]};
  g.n_O2 = {v[9], v[10], v[11]};
  g.width = v[12];
  g.X_OG.translation() = Eigen::Vector3d(v[13], v[14], v[15]);
  g.X_OG.linear() = Eigen::Quaterniond(v[16], v[17], v[18], v[19]).normalized().toRotationMatrix();
  return g;
}

template <typename Range>
bool Contains(const Range& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// "'a', 'b'" for a CHECK (column IN (...)) constraint.
template <typename Range>
std::string SqlList(const Range& names) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += ", ";
    out += "'" + std::string(name) + "'";
  }
  return out;
}

template <typename Enum, std::size_t N>
std::string SqlEnumList(const std::array<Enum, N>& values) {
  std::vector<std::string_view> names;
  names.reserve(N);
  for (Enum v : values) names.push_back(ToString(v));
  return SqlList(names);
}

std::string Placeholders(int n) {
  std::string out = "?";
  for (int i = 1; i < n; ++i) out += ", ?";
  return out;
}

// The end pose of an episode, added to version 3's episodes by its upgrade.
constexpr char kEndPoseColumns[] =
    "end_t_x REAL, end_t_y REAL, end_t_z REAL, end_q_w REAL, end_q_x REAL, end_q_y REAL, "
    "end_q_z REAL";
// What ended an episode early and the path it came in along, added by version 4's upgrade.
constexpr const char* kDetailColumns[] = {"note TEXT", "approach BLOB"};

// The perturbed copies of a run's successes (the robustness and alignment indices): copy k
// re-simulates success grasp_id with its pose moved. Written after the run's episodes.
constexpr char kPerturbedTable[] = R"(CREATE TABLE perturbed (
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  copy INTEGER NOT NULL CHECK (copy >= 0),
  grasp_id INTEGER NOT NULL,
  outcome TEXT NOT NULL CHECK (outcome IN ($OUTCOMES)),
  reason TEXT NOT NULL CHECK (reason IN ($REASONS)),
  epsilon REAL,
  interference REAL,
  slip REAL,
  $END_POSE_COLUMNS,
  $DETAIL_COLUMNS,
  PRIMARY KEY (run_id, copy)
) WITHOUT ROWID;
CREATE TRIGGER perturbed_need_running_run BEFORE INSERT ON perturbed
WHEN (SELECT status FROM runs WHERE id = NEW.run_id) IS NOT 'running'
BEGIN
  SELECT RAISE(ABORT, 'the run is missing or not running');
END;)";

// The schema, with each $LIST replaced by the names the code uses, so the CHECKs and the
// enums cannot drift apart.
constexpr char kSchemaTemplate[] = R"(
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ($RUN_KINDS)),
  task_file TEXT NOT NULL,
  gripper_file TEXT NOT NULL,
  seed INTEGER NOT NULL,
  settings_json TEXT NOT NULL CHECK (json_valid(settings_json)),
  status TEXT NOT NULL DEFAULT 'running' CHECK (status IN ('running', 'complete')),
  started_at TEXT NOT NULL DEFAULT ($NOW),
  finished_at TEXT,
  summary_json TEXT CHECK (summary_json IS NULL OR json_valid(summary_json)),
  CHECK ((status = 'complete') = (finished_at IS NOT NULL)),
  CHECK ((status = 'complete') = (summary_json IS NOT NULL))
);
CREATE TABLE stages (
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  name TEXT NOT NULL CHECK (name IN ($STAGES)),
  count INTEGER NOT NULL CHECK (count >= 0),
  seconds REAL NOT NULL CHECK (seconds >= 0),
  written_at TEXT NOT NULL DEFAULT ($NOW),
  UNIQUE (run_id, name)
);
CREATE TRIGGER stages_need_running_run BEFORE INSERT ON stages
WHEN (SELECT status FROM runs WHERE id = NEW.run_id) IS NOT 'running'
BEGIN
  SELECT RAISE(ABORT, 'the run is missing or not running');
END;
CREATE TABLE grasps (
  run_id INTEGER NOT NULL,
  database TEXT NOT NULL CHECK (database IN ($GRASP_DATABASES)),
  grasp_id INTEGER NOT NULL,
  p1_x REAL NOT NULL, p1_y REAL NOT NULL, p1_z REAL NOT NULL,
  n1_x REAL NOT NULL, n1_y REAL NOT NULL, n1_z REAL NOT NULL,
  p2_x REAL NOT NULL, p2_y REAL NOT NULL, p2_z REAL NOT NULL,
  n2_x REAL NOT NULL, n2_y REAL NOT NULL, n2_z REAL NOT NULL,
  width REAL NOT NULL,
  t_x REAL NOT NULL, t_y REAL NOT NULL, t_z REAL NOT NULL,
  q_w REAL NOT NULL CHECK (q_w >= 0), q_x REAL NOT NULL, q_y REAL NOT NULL, q_z REAL NOT NULL,
  PRIMARY KEY (run_id, database, grasp_id),
  FOREIGN KEY (run_id, database) REFERENCES stages (run_id, name) ON DELETE CASCADE
) WITHOUT ROWID;
CREATE TABLE episodes (
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  grasp_id INTEGER NOT NULL,
  outcome TEXT NOT NULL CHECK (outcome IN ($OUTCOMES)),
  reason TEXT NOT NULL CHECK (reason IN ($REASONS)),
  epsilon REAL,
  interference REAL,
  slip REAL,
  $END_POSE_COLUMNS,
  $DETAIL_COLUMNS,
  PRIMARY KEY (run_id, grasp_id)
) WITHOUT ROWID;
CREATE TRIGGER episodes_need_open_episodes BEFORE INSERT ON episodes
WHEN (SELECT status FROM runs WHERE id = NEW.run_id) IS NOT 'running'
  OR EXISTS (SELECT 1 FROM stages WHERE run_id = NEW.run_id AND name = '$EPISODES_STAGE')
BEGIN
  SELECT RAISE(ABORT, 'the run is missing, not running, or its episodes are complete');
END;
$PERTURBED_TABLE
CREATE TABLE meta (
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL
) WITHOUT ROWID;
PRAGMA application_id = $APPLICATION_ID;
PRAGMA user_version = $SCHEMA_VERSION;
)";

// `sql` with each $TOKEN of the schema replaced.
std::string Substituted(std::string sql) {
  std::vector<std::string_view> stages(kGraspDatabases.begin(), kGraspDatabases.end());
  stages.push_back(kEpisodesStage);
  const std::pair<std::string_view, std::string> substitutions[] = {
      {"$PERTURBED_TABLE", kPerturbedTable},
      {"$END_POSE_COLUMNS", kEndPoseColumns},
      {"$DETAIL_COLUMNS", std::string(kDetailColumns[0]) + ", " + kDetailColumns[1]},
      {"$RUN_KINDS", SqlList(kRunKinds)},
      {"$STAGES", SqlList(stages)},
      {"$EPISODES_STAGE", std::string(kEpisodesStage)},
      {"$GRASP_DATABASES", SqlList(kGraspDatabases)},
      {"$OUTCOMES", SqlEnumList(kAllOutcomes)},
      {"$REASONS", SqlEnumList(kAllFailureReasons)},
      {"$NOW", kNow},
      {"$APPLICATION_ID", std::to_string(kApplicationId)},
      {"$SCHEMA_VERSION", std::to_string(kSchemaVersion)}};
  for (const auto& [token, value] : substitutions) {
    for (std::size_t at = sql.find(token); at != std::string::npos;
         at = sql.find(token, at + value.size())) {
      sql.replace(at, token.size(), value);
    }
  }
  return sql;
}

std::string SchemaSql() { return Substituted(kSchemaTemplate); }

// From version 3: the end pose columns and the perturbed table (with the details); from 4,
// the details of both tables. Nothing else moves.
std::string UpgradeSql(int version) {
  std::string sql;
  if (version == 3) {
    for (const char* column :
         {"end_t_x", "end_t_y", "end_t_z", "end_q_w", "end_q_x", "end_q_y", "end_q_z"}) {
      sql += std::string("ALTER TABLE episodes ADD COLUMN ") + column + " REAL;\n";
    }
    sql += Substituted(kPerturbedTable) + "\n";
  }
  for (const char* table : {"episodes", "perturbed"}) {
    if (version == 3 && std::string_view(table) == "perturbed") continue;  // made whole above
    for (const char* column : kDetailColumns) {
      sql += std::string("ALTER TABLE ") + table + " ADD COLUMN " + column + ";\n";
    }
  }
  return sql + "PRAGMA user_version = " + std::to_string(kSchemaVersion) + ";";
}

std::string Hex(int value) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%08x", static_cast<unsigned>(value));
  return buffer;
}

struct ConnectionCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

// Resets a cached statement on scope exit, which ends its read snapshot (a WAL reader
// left open blocks checkpoints) and readies it for reuse.
class Use {
 public:
  explicit Use(const StatementPtr& statement) : s_(statement.get()) {}
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;
  ~Use() { sqlite3_reset(s_); }
  sqlite3_stmt* get() const { return s_; }

 private:
  sqlite3_stmt* s_;
};

// Rolls back unless the transaction was committed. A failed COMMIT may leave it open, and
// some errors roll it back already. A ROLLBACK error here has nowhere to go, and closing the
// connection rolls back anyway.
class RollbackGuard {
 public:
  explicit RollbackGuard(sqlite3* db) : db_(db) {}
  RollbackGuard(const RollbackGuard&) = delete;
  RollbackGuard& operator=(const RollbackGuard&) = delete;
  ~RollbackGuard() {
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  sqlite3* db_;
};

}  // namespace

class Store::Impl {
 public:
  Impl(std::string path, std::unique_ptr<sqlite3, ConnectionCloser> db)
      : path_(std::move(path)), db_(std::move(db)) {}

  // Read-only: nothing is written in or beside the file, and an empty one is no store.
  void Initialize(bool read_only);
  // Reads every page (PRAGMA quick_check): a damaged page is found at once, not when some
  // later query happens to read it, or never.
  void CheckIntact();
  void PrepareStatements();

  const std::string& path() const { return path_; }

  // A damaged file, a full disk or a file the system will not let us read or write (a file
  // size limit, a permission) is the user's to mend (exit 2); any other failure is ours.
  [[noreturn]] void Fail(std::string_view doing) const {
    const std::string what = std::string(doing) + ": " + sqlite3_errmsg(db_.get());
    switch (sqlite3_errcode(db_.get())) {
      case SQLITE_CORRUPT:
      case SQLITE_NOTADB:
        ThrowInputError({path_}, "the store is damaged (" + what + ")");
      case SQLITE_FULL:
        ThrowInputError({path_}, "the disk is full (" + what + ")");
      case SQLITE_IOERR:
      case SQLITE_CANTOPEN:
      case SQLITE_READONLY:
      case SQLITE_PERM: {
        const int error = sqlite3_system_errno(db_.get());
        ThrowInputError({path_}, "the store cannot be written or read (" + what +
                                     (error ? std::string(": ") + std::strerror(error) : "") + ")");
      }
      default:
        throw std::runtime_error(path_ + ": " + what);
    }
  }
  void Check(int rc, std::string_view doing) const {
    if (rc != SQLITE_OK) Fail(doing);
  }
  void Exec(const std::string& sql, std::string_view doing) const {
    Check(sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr), doing);
  }
  // True while `s` yields rows, false when it is done.
  bool Step(sqlite3_stmt* s, std::string_view doing) const {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(doing);
  }
  void Bind(sqlite3_stmt* s, int i, std::int64_t v, std::string_view doing) const {
    Check(sqlite3_bind_int64(s, i, v), doing);
  }
  // NaN binds as NULL: SQLite has no NaN.
  void Bind(sqlite3_stmt* s, int i, double v, std::string_view doing) const {
    Check(sqlite3_bind_double(s, i, v), doing);
  }
  void Bind(sqlite3_stmt* s, int i, std::string_view v, std::string_view doing) const {
    Check(sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT), doing);
  }

  // Binds e's kEpisodeColumns from parameter `first` on.
  void BindEpisode(sqlite3_stmt* s, int first, const EpisodeRecord& e,
                   std::string_view doing) const;

  // Writes one stage row and, through `write_rows`, its rows in one transaction.
  void WriteStage(std::int64_t run, std::string_view name, std::size_t count, double seconds,
                  const std::function<void(const std::string& doing)>& write_rows);

  std::string path_;
  std::unique_ptr<sqlite3, ConnectionCloser> db_;
  // Declared after db_ so that they are finalized before it closes.
  StatementPtr insert_run_, finish_run_, select_status_, select_runs_, insert_stage_,
      select_stages_, insert_grasp_, select_grasps_, insert_episode_, select_episodes_,
      count_episodes_, insert_perturbed_, select_perturbed_, set_meta_, select_meta_;

  // Runs `sql` once with `values` bound to ?1, ?2, …; returns the number of changed rows.
  int Run(const std::string& sql, const std::vector<std::int64_t>& values,
          std::string_view doing) const;

 private:
  enum class Layout { kEmpty, kUpgradable, kStore };
  // The file's layout; for an upgradable one, its version goes to version_.
  Layout Inspect();
  int version_{kSchemaVersion};
  StatementPtr Prepare(const std::string& sql) const;
};

Store::Impl::Layout Store::Impl::Inspect() {
  // Read-only, so a foreign file is left exactly as it was.
  sqlite3_stmt* raw = nullptr;
  int rc = sqlite3_prepare_v2(db_.get(),
                              "SELECT (SELECT application_id FROM pragma_application_id), "
                              "(SELECT user_version FROM pragma_user_version), "
                              "(SELECT count(*) FROM sqlite_schema)",
                              -1, &raw, nullptr);
  const StatementPtr s(raw);
  if (rc == SQLITE_OK) {
    rc = sqlite3_step(s.get());
    if (rc == SQLITE_ROW) rc = SQLITE_OK;
  }
  // The file the user named fails to read its own header: it is not a store of ours.
  if (rc == SQLITE_NOTADB || rc == SQLITE_ERROR) {
    ThrowInputError({path_}, std::string("not a gripper-eval store: ") + sqlite3_errmsg(db_.get()));
  }
  Check(rc, "reading the store header");
  const int application_id = sqlite3_column_int(s.get(), 0);
  const int version = sqlite3_column_int(s.get(), 1);
  const int objects = sqlite3_column_int(s.get(), 2);
  if (application_id == 0 && version == 0 && objects == 0) return Layout::kEmpty;
  if (application_id != kApplicationId) {
    ThrowInputError({path_}, "not a gripper-eval store: application_id " + Hex(application_id) +
                                 ", expected " + Hex(kApplicationId));
  }
  if (version >= kOldestUpgradable && version < kSchemaVersion) {
    version_ = version;
    return Layout::kUpgradable;
  }
  if (version != kSchemaVersion) {
    ThrowInputError({path_}, "store schema version " + std::to_string(version) +
                                 ", but this build reads version " +
                                 std::to_string(kSchemaVersion));
  }
  return Layout::kStore;
}

StatementPtr Store::Impl::Prepare(const std::string& sql) const {
  sqlite3_stmt* raw = nullptr;
  Check(sqlite3_prepare_v3(db_.get(), sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &raw, nullptr),
        "preparing " + sql);
  return StatementPtr(raw);
}

void Store::Impl::Initialize(bool read_only) {
  if (!read_only && sqlite3_db_readonly(db_.get(), "main") == 1) {
    ThrowInputError({path_}, "store is read-only");
  }
  Check(sqlite3_busy_timeout(db_.get(), kBusyTimeoutMs), "setting the busy timeout");
  const Layout layout = Inspect();
  if (layout != Layout::kEmpty) CheckIntact();
  if (read_only) {
    if (layout == Layout::kEmpty) ThrowInputError({path_}, "empty file: not a gripper-eval store");
    if (layout == Layout::kUpgradable) {
      ThrowInputError({path_}, "store schema version " + std::to_string(version_) +
                                   ": a command that writes to it (resuming its study) upgrades "
                                   "it to version " +
                                   std::to_string(kSchemaVersion) + " first");
    }
    Exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
    PrepareStatements();
    return;
  }

  // WAL: readers never block the writer, and a killed writer's uncommitted frames are
  // discarded on the next open. The mode is stored in the file.
  {
    const StatementPtr s = Prepare("PRAGMA journal_mode = WAL");
    const char* doing = "switching to WAL";
    if (!Step(s.get(), doing)) Fail(doing);
    const std::string mode = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0));
    if (mode != "wal") {
      throw std::runtime_error(path_ + ": " + doing + ": journal mode stayed '" + mode + "'");
    }
  }
  // FULL syncs the WAL at each commit. We commit once per stage, so that costs milliseconds
  // against stages that take seconds, and buys that a stage or run recorded as complete also
  // survives power loss (NORMAL keeps atomicity but may lose the last commits).
  Exec("PRAGMA synchronous = FULL", "setting synchronous");
  Exec("PRAGMA foreign_keys = ON", "enabling foreign keys");

  if (layout == Layout::kEmpty) {
    const char* doing = "creating the schema";
    // IMMEDIATE takes the write lock up front, where the busy timeout applies; a deferred
    // transaction that upgrades later can fail with SQLITE_BUSY regardless of the timeout.
    Exec("BEGIN IMMEDIATE", doing);
    const RollbackGuard guard(db_.get());
    // Another process may have created it since the check above.
    if (Inspect() == Layout::kEmpty) Exec(SchemaSql(), doing);
    Exec("COMMIT", doing);
  } else if (layout == Layout::kUpgradable) {
    const char* doing = "upgrading the schema";
    Exec("BEGIN IMMEDIATE", doing);
    const RollbackGuard guard(db_.get());
    if (Inspect() == Layout::kUpgradable) Exec(UpgradeSql(version_), doing);
    Exec("COMMIT", doing);
  }
  PrepareStatements();
}

void Store::Impl::CheckIntact() {
  const char* doing = "checking the store's pages";
  const StatementPtr s = Prepare("PRAGMA quick_check(1)");
  if (!Step(s.get(), doing)) Fail(doing);
  const std::string verdict = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0));
  if (verdict != "ok") ThrowInputError({path_}, "the store is damaged (" + verdict + ")");
}

void Store::Impl::PrepareStatements() {
  insert_run_ = Prepare(
      "INSERT INTO runs (kind, task_file, gripper_file, seed, settings_json) "
      "VALUES (?, ?, ?, ?, ?)");
  finish_run_ = Prepare(std::string("UPDATE runs SET status = 'complete', finished_at = ") + kNow +
                        ", summary_json = ? WHERE id = ? AND status = 'running'");
  select_status_ = Prepare("SELECT status FROM runs WHERE id = ?");
  select_runs_ = Prepare(
      "SELECT id, kind, task_file, gripper_file, seed, settings_json, status, summary_json "
      "FROM runs ORDER BY id");
  insert_stage_ = Prepare("INSERT INTO stages (run_id, name, count, seconds) VALUES (?, ?, ?, ?)");
  select_stages_ =
      Prepare("SELECT name, count, seconds FROM stages WHERE run_id = ? ORDER BY rowid");
  insert_grasp_ =
      Prepare(std::string("INSERT INTO grasps (run_id, database, grasp_id, ") + kGraspValueColumns +
              ") VALUES (" + Placeholders(3 + kNumGraspValues) + ")");
  select_grasps_ = Prepare(std::string("SELECT grasp_id, ") + kGraspValueColumns +
                           " FROM grasps WHERE run_id = ? AND database = ? ORDER BY grasp_id");
  insert_episode_ =
      Prepare(std::string("INSERT INTO episodes (run_id, grasp_id, ") + kEpisodeColumns +
              ") VALUES (" + Placeholders(2 + kNumEpisodeColumns) + ")");
  select_episodes_ = Prepare(std::string("SELECT grasp_id, ") + kEpisodeColumns +
                             " FROM episodes WHERE run_id = ? ORDER BY grasp_id");
  insert_perturbed_ =
      Prepare(std::string("INSERT INTO perturbed (run_id, copy, grasp_id, ") + kEpisodeColumns +
              ") VALUES (" + Placeholders(3 + kNumEpisodeColumns) + ")");
  select_perturbed_ = Prepare(std::string("SELECT copy, grasp_id, ") + kEpisodeColumns +
                              " FROM perturbed WHERE run_id = ? ORDER BY copy");
  count_episodes_ = Prepare("SELECT count(*) FROM episodes WHERE run_id = ?");
  set_meta_ = Prepare("INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)");
  select_meta_ = Prepare("SELECT value FROM meta WHERE key = ?");
}

int Store::Impl::Run(const std::string& sql, const std::vector<std::int64_t>& values,
                     std::string_view doing) const {
  sqlite3_stmt* raw = nullptr;
  Check(sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &raw, nullptr), doing);
  const StatementPtr s(raw);
  for (std::size_t i = 0; i < values.size(); ++i) {
    Bind(s.get(), static_cast<int>(i + 1), values[i], doing);
  }
  while (Step(s.get(), doing)) {
  }
  return sqlite3_changes(db_.get());
}

void Store::Impl::WriteStage(std::int64_t run, std::string_view name, std::size_t count,
                             double seconds,
                             const std::function<void(const std::string& doing)>& write_rows) {
  const std::string doing =
      "writing stage '" + std::string(name) + "' of run " + std::to_string(run);
  Exec("BEGIN IMMEDIATE", doing);  // see Initialize()
  const RollbackGuard guard(db_.get());
  {
    // First, so that a duplicate stage fails before any row is written.
    const Use s(insert_stage_);
    Bind(s.get(), 1, run, doing);
    Bind(s.get(), 2, name, doing);
    Bind(s.get(), 3, static_cast<std::int64_t>(count), doing);
    Bind(s.get(), 4, seconds, doing);
    Step(s.get(), doing);
  }
  write_rows(doing);
  Exec("COMMIT", doing);
}

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::~Store() = default;

namespace {

// `path` as an SQLite URI (RFC 3986 percent-encoding) with the given mode: so that no file
// name is taken for a URI of its own, and so that a store ATTACHed for reading is opened
// read-only.
std::string FileUri(const std::string& path, const char* mode) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const unsigned char c : std::filesystem::absolute(path).string()) {
    if (std::isalnum(c) || std::strchr("/-._~", c) != nullptr) {
      uri += static_cast<char>(c);
    } else {
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 15];
    }
  }
  return uri + "?mode=" + mode;
}

// The URI that opens `path` read-only. Without a write-ahead log beside it the file holds the
// whole store, and it is opened immutable: SQLite then needs no -shm file, which it could not
// create in a read-only folder. With one (its writer was killed, or still runs), the log is
// read as usual, which needs the folder writable.
std::string ReadOnlyUri(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowInputError({path}, "no such store");
  const std::string wal = path + "-wal";
  if (!std::filesystem::exists(wal, ec)) return FileUri(path, "ro") + "&immutable=1";
  const std::string folder = std::filesystem::absolute(path).parent_path().string();
  if (access(folder.c_str(), W_OK) != 0) {
    ThrowInputError({path}, "its write-ahead log " + wal +
                                " (left by a run that was stopped) can only be read in a "
                                "writable folder: resume that run, or copy the store and its "
                                "log somewhere writable");
  }
  return FileUri(path, "ro");
}

}  // namespace

std::unique_ptr<Store> Store::Open(const std::string& path, Access access) {
  const bool read_only = access == Access::kReadOnly;
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(
      (read_only ? ReadOnlyUri(path) : FileUri(path, "rwc")).c_str(), &raw,
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
          SQLITE_OPEN_URI,
      nullptr);
  // Owned even on failure: SQLite requires closing a handle that failed to open.
  std::unique_ptr<sqlite3, ConnectionCloser> db(raw);
  if (rc != SQLITE_OK) {
    ThrowInputError({path}, std::string("cannot open store: ") +
                                (raw != nullptr ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  }
  auto impl = std::make_unique<Impl>(path, std::move(db));
  impl->Initialize(read_only);
  return std::unique_ptr<Store>(new Store(std::move(impl)));
}

const std::string& Store::path() const { return impl_->path(); }

std::int64_t Store::BeginRun(const RunInfo& info) {
  GE_DEMAND(Contains(kRunKinds, info.kind));
  const std::string doing = "beginning a run of kind '" + info.kind + "'";
  const Use s(impl_->insert_run_);
  impl_->Bind(s.get(), 1, info.kind, doing);
  impl_->Bind(s.get(), 2, info.task_file, doing);
  impl_->Bind(s.get(), 3, info.gripper_file, doing);
  impl_->Bind(s.get(), 4, static_cast<std::int64_t>(info.seed), doing);
  impl_->Bind(s.get(), 5, info.settings_json, doing);
  impl_->Step(s.get(), doing);
  return sqlite3_last_insert_rowid(impl_->db_.get());
}

void Store::FinishRun(std::int64_t run, const std::string& summary_json) {
  const std::string doing = "finishing run " + std::to_string(run);
  const Use s(impl_->finish_run_);
  impl_->Bind(s.get(), 1, summary_json, doing);
  impl_->Bind(s.get(), 2, run, doing);
  impl_->Step(s.get(), doing);
  if (sqlite3_changes(impl_->db_.get()) != 1) {
    throw std::runtime_error(impl_->path_ + ": " + doing + ": no running run with that id");
  }
}

RunStatus Store::Status(std::int64_t run) const {
  const std::string doing = "reading the status of run " + std::to_string(run);
  const Use s(impl_->select_status_);
  impl_->Bind(s.get(), 1, run, doing);
  if (!impl_->Step(s.get(), doing)) {
    throw std::runtime_error(impl_->path_ + ": " + doing + ": no run with that id");
  }
  const std::string status = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0));
  return status == "complete" ? RunStatus::kComplete : RunStatus::kRunning;
}

void Store::WriteGraspStage(std::int64_t run, std::string_view database,
                            const std::vector<GraspRecord>& grasps, double seconds) {
  GE_DEMAND(Contains(kGraspDatabases, database));
  impl_->WriteStage(run, database, grasps.size(), seconds, [&](const std::string& doing) {
    const Use s(impl_->insert_grasp_);
    // Bindings survive sqlite3_reset, so the stage's key is bound once.
    impl_->Bind(s.get(), 1, run, doing);
    impl_->Bind(s.get(), 2, database, doing);
    for (const GraspRecord& g : grasps) {
      impl_->Bind(s.get(), 3, g.id, doing);
      const GraspValues values = ToValues(g);
      for (int i = 0; i < kNumGraspValues; ++i) impl_->Bind(s.get(), 4 + i, values[i], doing);
      impl_->Step(s.get(), doing);
      sqlite3_reset(s.get());
    }
  });
}

void Store::AppendEpisodes(std::int64_t run, const std::vector<EpisodeRecord>& episodes) {
  const std::string doing =
      "appending " + std::to_string(episodes.size()) + " episodes to run " + std::to_string(run);
  impl_->Exec("BEGIN IMMEDIATE", doing);  // see Initialize()
  const RollbackGuard guard(impl_->db_.get());
  {
    const Use s(impl_->insert_episode_);
    impl_->Bind(s.get(), 1, run, doing);
    for (const EpisodeRecord& e : episodes) {
      impl_->Bind(s.get(), 2, e.grasp_id, doing);
      impl_->BindEpisode(s.get(), 3, e, doing);
      impl_->Step(s.get(), doing);
      sqlite3_reset(s.get());
    }
  }
  impl_->Exec("COMMIT", doing);
}

void Store::AppendPerturbed(std::int64_t run, const std::vector<PerturbedEpisode>& copies) {
  const std::string doing = "appending " + std::to_string(copies.size()) +
                            " perturbed episodes to run " + std::to_string(run);
  impl_->Exec("BEGIN IMMEDIATE", doing);  // see Initialize()
  const RollbackGuard guard(impl_->db_.get());
  {
    const Use s(impl_->insert_perturbed_);
    impl_->Bind(s.get(), 1, run, doing);
    for (const PerturbedEpisode& c : copies) {
      impl_->Bind(s.get(), 2, c.copy, doing);
      impl_->Bind(s.get(), 3, c.episode.grasp_id, doing);
      impl_->BindEpisode(s.get(), 4, c.episode, doing);
      impl_->Step(s.get(), doing);
      sqlite3_reset(s.get());
    }
  }
  impl_->Exec("COMMIT", doing);
}

void Store::FinishEpisodes(std::int64_t run, double seconds) {
  std::int64_t count = 0;
  {
    const std::string doing = "counting the episodes of run " + std::to_string(run);
    const Use s(impl_->count_episodes_);
    impl_->Bind(s.get(), 1, run, doing);
    if (impl_->Step(s.get(), doing)) count = sqlite3_column_int64(s.get(), 0);
  }
  impl_->WriteStage(run, kEpisodesStage, static_cast<std::size_t>(count), seconds,
                    [](const std::string&) {});
}

std::vector<GraspRecord> Store::ReadGrasps(std::int64_t run, std::string_view database) const {
  GE_DEMAND(Contains(kGraspDatabases, database));
  const std::string doing =
      "reading database '" + std::string(database) + "' of run " + std::to_string(run);
  const Use s(impl_->select_grasps_);
  impl_->Bind(s.get(), 1, run, doing);
  impl_->Bind(s.get(), 2, database, doing);
  std::vector<GraspRecord> grasps;
  while (impl_->Step(s.get(), doing)) {
    GraspValues values;
    for (int i = 0; i < kNumGraspValues; ++i) values[i] = sqlite3_column_double(s.get(), 1 + i);
    grasps.push_back(FromValues(sqlite3_column_int64(s.get(), 0), values));
  }
  return grasps;
}

namespace {

std::string_view ColumnText(sqlite3_stmt* s, int i) {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return {text != nullptr ? text : "", static_cast<std::size_t>(sqlite3_column_bytes(s, i))};
}

double ColumnFigure(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                  : sqlite3_column_double(s, i);
}

// The schema's CHECK constraints admit only ToString() names, so a miss means the file
// was edited by hand: the user's to mend.
template <typename Enum, std::size_t N>
Enum Parse(const std::array<Enum, N>& values, std::string_view text, const std::string& where) {
  for (Enum v : values) {
    if (ToString(v) == text) return v;
  }
  throw InputError(where + ": unknown value '" + std::string(text) + "'");
}

// The episode whose grasp id is column `first` and kEpisodeColumns follow it.
EpisodeRecord ReadEpisode(sqlite3_stmt* s, int first, const std::string& where) {
  EpisodeRecord e;
  e.grasp_id = sqlite3_column_int64(s, first);
  e.outcome = Parse(kAllOutcomes, ColumnText(s, first + 1), where);
  e.reason = Parse(kAllFailureReasons, ColumnText(s, first + 2), where);
  e.epsilon = ColumnFigure(s, first + 3);
  e.interference = ColumnFigure(s, first + 4);
  e.slip = ColumnFigure(s, first + 5);
  if (sqlite3_column_type(s, first + 6) != SQLITE_NULL) {
    PoseRecord pose;
    for (int i = 0; i < 3; ++i) pose.t[i] = sqlite3_column_double(s, first + 6 + i);
    for (int i = 0; i < 4; ++i) pose.q[i] = sqlite3_column_double(s, first + 9 + i);
    e.X_GO_end = pose;
  }
  if (sqlite3_column_type(s, first + 13) != SQLITE_NULL) e.note = ColumnText(s, first + 13);
  // A blob need not be aligned for doubles: copied out, not cast.
  const void* blob = sqlite3_column_blob(s, first + 14);
  const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(s, first + 14));
  constexpr std::size_t kPoseBytes = 7 * sizeof(double);
  if (bytes % kPoseBytes != 0) {
    throw InputError(where + ": an approach of " + std::to_string(bytes) +
                     " bytes, not 7 doubles a pose");
  }
  std::vector<double> path(bytes / sizeof(double));
  if (bytes > 0) std::memcpy(path.data(), blob, bytes);
  for (std::size_t k = 0; k < path.size(); k += 7) {
    PoseRecord X;
    std::copy(path.begin() + static_cast<std::ptrdiff_t>(k),
              path.begin() + static_cast<std::ptrdiff_t>(k + 3), X.t.begin());
    std::copy(path.begin() + static_cast<std::ptrdiff_t>(k + 3),
              path.begin() + static_cast<std::ptrdiff_t>(k + 7), X.q.begin());
    e.approach.push_back(X);
  }
  return e;
}

}  // namespace

void Store::Impl::BindEpisode(sqlite3_stmt* s, int first, const EpisodeRecord& e,
                              std::string_view doing) const {
  Bind(s, first, ToString(e.outcome), doing);
  Bind(s, first + 1, ToString(e.reason), doing);
  Bind(s, first + 2, e.epsilon, doing);
  Bind(s, first + 3, e.interference, doing);
  Bind(s, first + 4, e.slip, doing);
  for (int i = 0; i < 7; ++i) {
    const int at = first + 5 + i;
    if (!e.X_GO_end) {
      Check(sqlite3_bind_null(s, at), doing);
    } else {
      Bind(s, at, i < 3 ? e.X_GO_end->t[i] : e.X_GO_end->q[i - 3], doing);
    }
  }
  if (e.note.empty()) {
    Check(sqlite3_bind_null(s, first + 12), doing);
  } else {
    Bind(s, first + 12, std::string_view(e.note), doing);
  }
  std::vector<double> path;
  for (const PoseRecord& X : e.approach) {
    path.insert(path.end(), X.t.begin(), X.t.end());
    path.insert(path.end(), X.q.begin(), X.q.end());
  }
  if (path.empty()) {
    Check(sqlite3_bind_null(s, first + 13), doing);
  } else {
    Check(sqlite3_bind_blob64(s, first + 13, path.data(), path.size() * sizeof(double),
                              SQLITE_TRANSIENT),
          doing);
  }
}

std::vector<EpisodeRecord> Store::ReadEpisodes(std::int64_t run) const {
  const std::string doing = "reading the episodes of run " + std::to_string(run);
  const Use s(impl_->select_episodes_);
  impl_->Bind(s.get(), 1, run, doing);
  std::vector<EpisodeRecord> episodes;
  const std::string where = impl_->path_ + ": " + doing;
  while (impl_->Step(s.get(), doing)) episodes.push_back(ReadEpisode(s.get(), 0, where));
  return episodes;
}

std::vector<PerturbedEpisode> Store::ReadPerturbed(std::int64_t run) const {
  const std::string doing = "reading the perturbed episodes of run " + std::to_string(run);
  const Use s(impl_->select_perturbed_);
  impl_->Bind(s.get(), 1, run, doing);
  std::vector<PerturbedEpisode> copies;
  const std::string where = impl_->path_ + ": " + doing;
  while (impl_->Step(s.get(), doing)) {
    copies.push_back({sqlite3_column_int64(s.get(), 0), ReadEpisode(s.get(), 1, where)});
  }
  return copies;
}

std::vector<StageInfo> Store::Stages(std::int64_t run) const {
  const std::string doing = "reading the stages of run " + std::to_string(run);
  const Use s(impl_->select_stages_);
  impl_->Bind(s.get(), 1, run, doing);
  std::vector<StageInfo> stages;
  while (impl_->Step(s.get(), doing)) {
    stages.push_back({std::string(ColumnText(s.get(), 0)), sqlite3_column_int64(s.get(), 1),
                      sqlite3_column_double(s.get(), 2)});
  }
  return stages;
}

std::vector<RunRecord> Store::Runs() const {
  const char* doing = "listing the runs";
  const Use s(impl_->select_runs_);
  std::vector<RunRecord> runs;
  while (impl_->Step(s.get(), doing)) {
    RunRecord r;
    r.id = sqlite3_column_int64(s.get(), 0);
    r.info.kind = ColumnText(s.get(), 1);
    r.info.task_file = ColumnText(s.get(), 2);
    r.info.gripper_file = ColumnText(s.get(), 3);
    r.info.seed = static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 4));
    r.info.settings_json = ColumnText(s.get(), 5);
    r.status = ColumnText(s.get(), 6) == "complete" ? RunStatus::kComplete : RunStatus::kRunning;
    r.summary_json = ColumnText(s.get(), 7);
    runs.push_back(std::move(r));
  }
  return runs;
}

void Store::SetMeta(std::string_view key, std::string_view value) {
  const std::string doing = "setting '" + std::string(key) + "'";
  const Use s(impl_->set_meta_);
  impl_->Bind(s.get(), 1, key, doing);
  impl_->Bind(s.get(), 2, value, doing);
  impl_->Step(s.get(), doing);
}

std::optional<std::string> Store::Meta(std::string_view key) const {
  const std::string doing = "reading '" + std::string(key) + "'";
  const Use s(impl_->select_meta_);
  impl_->Bind(s.get(), 1, key, doing);
  if (!impl_->Step(s.get(), doing)) return std::nullopt;
  return std::string(ColumnText(s.get(), 0));
}

std::int64_t Store::CopyRun(const std::string& source_path, std::int64_t source_run) {
  // Opening it first checks that it is a store of this schema version.
  Open(source_path, Access::kReadOnly);
  const std::string doing = "copying run " + std::to_string(source_run) + " of " + source_path;
  {
    sqlite3_stmt* raw = nullptr;
    impl_->Check(
        sqlite3_prepare_v2(impl_->db_.get(), "ATTACH DATABASE ? AS source", -1, &raw, nullptr),
        doing);
    const StatementPtr attach(raw);
    impl_->Bind(attach.get(), 1, std::string_view(ReadOnlyUri(source_path)), doing);
    impl_->Step(attach.get(), doing);
  }
  struct Detach {
    sqlite3* db;
    ~Detach() { sqlite3_exec(db, "DETACH DATABASE source", nullptr, nullptr, nullptr); }
  } detach{impl_->db_.get()};

  impl_->Exec("BEGIN IMMEDIATE", doing);  // see Initialize()
  std::int64_t run = 0;
  {
    const RollbackGuard guard(impl_->db_.get());
    // Running while its rows go in, as the triggers require; complete at the end.
    if (impl_->Run("INSERT INTO runs (kind, task_file, gripper_file, seed, settings_json, "
                   "started_at) SELECT kind, task_file, gripper_file, seed, settings_json, "
                   "started_at FROM source.runs WHERE id = ?1 AND status = 'complete'",
                   {source_run}, doing) != 1) {
      ThrowInputError({source_path}, "has no complete run " + std::to_string(source_run));
    }
    run = sqlite3_last_insert_rowid(impl_->db_.get());
    const std::string stage_copy =
        "INSERT INTO stages (run_id, name, count, seconds, written_at) SELECT ?2, name, count, "
        "seconds, written_at FROM source.stages WHERE run_id = ?1 AND name ";
    const std::string episodes_stage = "'" + std::string(kEpisodesStage) + "'";
    impl_->Run(stage_copy + "!= " + episodes_stage + " ORDER BY rowid", {source_run, run}, doing);
    impl_->Run(std::string("INSERT INTO grasps (run_id, database, grasp_id, ") +
                   kGraspValueColumns + ") SELECT ?2, database, grasp_id, " + kGraspValueColumns +
                   " FROM source.grasps WHERE run_id = ?1",
               {source_run, run}, doing);
    impl_->Run(std::string("INSERT INTO episodes (run_id, grasp_id, ") + kEpisodeColumns +
                   ") SELECT ?2, grasp_id, " + kEpisodeColumns +
                   " FROM source.episodes WHERE run_id = ?1",
               {source_run, run}, doing);
    impl_->Run(std::string("INSERT INTO perturbed (run_id, copy, grasp_id, ") + kEpisodeColumns +
                   ") SELECT ?2, copy, grasp_id, " + kEpisodeColumns +
                   " FROM source.perturbed WHERE run_id = ?1",
               {source_run, run}, doing);
    impl_->Run(stage_copy + "= " + episodes_stage, {source_run, run}, doing);
    impl_->Run(
        "UPDATE runs SET (status, finished_at, summary_json) = (SELECT status, "
        "finished_at, summary_json FROM source.runs WHERE id = ?1) WHERE id = ?2",
        {source_run, run}, doing);
    impl_->Exec("COMMIT", doing);
  }
  return run;
}

}  // namespace ge::store
