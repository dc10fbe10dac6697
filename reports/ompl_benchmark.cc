#include "reports/ompl_benchmark.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "common/error.h"

namespace warmstart::reports {
namespace {

// One run of the export: a flight record (data = run = the record), or a solved problem of a
// solves record (data = the problem, run = its record).
struct Item {
  const nlohmann::json* data;
  const nlohmann::json* run;
};

using Value = std::function<std::string(const Item&)>;

struct PropertySpec {
  BenchmarkProperty property;
  Value value;
};

std::string Text(double x) {
  if (!std::isfinite(x)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// The value at a path of keys, nullptr when a key is absent.
const nlohmann::json* At(const nlohmann::json& record, const std::vector<std::string>& path) {
  const nlohmann::json* v = &record;
  for (const auto& key : path) {
    if (!v->is_object() || !v->contains(key)) return nullptr;
    v = &(*v)[key];
  }
  return v;
}

// The number at a path of keys, NaN when absent, null or not a number.
double NumberAt(const nlohmann::json& record, const std::vector<std::string>& path) {
  const nlohmann::json* v = At(record, path);
  return v != nullptr && v->is_number() ? v->get<double>() : std::nan("");
}

// The number at a path of keys of the item's data (or of its run record) as text, times
// `scale`: "" when absent, null or not a number; a boolean as 1 / 0.
Value Number(std::vector<std::string> path, double scale = 1.0, bool of_run = false) {
  return [path, scale, of_run](const Item& item) -> std::string {
    const nlohmann::json* v = At(of_run ? *item.run : *item.data, path);
    if (v == nullptr) return "";
    if (v->is_boolean()) return v->get<bool>() ? "1" : "0";
    if (!v->is_number()) return "";
    if (v->is_number_integer() && scale == 1.0) return v->dump();
    return Text(v->get<double>() * scale);
  };
}

// The index of a string field in its enum's values.
Value EnumIndex(std::string key, const std::vector<std::string>* values) {
  return [key, values](const Item& item) -> std::string {
    const std::string v = item.data->value(key, "");
    const auto it = std::find(values->begin(), values->end(), v.empty() ? "none" : v);
    return it == values->end() ? "" : std::to_string(it - values->begin());
  };
}

// The distinct values of a string field over `items`, sorted, "" spelled "none" and first.
std::vector<std::string> EnumValues(const std::vector<Item>& items, const std::string& key) {
  std::vector<std::string> values;
  for (const auto& item : items) {
    std::string v = item.data->value(key, "");
    if (v.empty()) v = "none";
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  std::sort(values.begin(), values.end(), [](const std::string& a, const std::string& b) {
    return a == "none" ? b != "none" : b == "none" ? false : a < b;
  });
  return values;
}

struct Layout {
  std::vector<PropertySpec> run, progress;
};

Layout FlightLayout(const std::vector<std::string>* failure_reasons) {
  Layout l;
  l.run = {
      {{"solved", "BOOLEAN"},
       [](const Item& item) -> std::string {
         const double failed = NumberAt(*item.data, {"failed_replans"});
         return std::isnan(failed) ? "" : failed == 0 ? "1" : "0";
       }},
      {{"success", "BOOLEAN"}, Number({"success"})},
      {{"failure_reason", "ENUM"}, EnumIndex("failure_reason", failure_reasons)},
      {{"time", "REAL"}, Number({"mean_replan_time_ms"}, 1e-3)},
      {{"median_time", "REAL"}, Number({"median_replan_time_ms"}, 1e-3)},
      {{"iterations", "REAL"}, Number({"mean_iterations"})},
      {{"median_iterations", "REAL"}, Number({"median_iterations"})},
      {{"evaluations", "REAL"}, Number({"mean_evaluations"})},
      {{"cost", "REAL"}, Number({"trajectory_cost"})},
      {{"cost_paper_text", "REAL"}, Number({"trajectory_cost_paper_text"})},
      {{"replans", "INTEGER"}, Number({"replans"})},
      {{"failed_replans", "INTEGER"}, Number({"failed_replans"})},
      {{"retried_replans", "INTEGER"}, Number({"retried_replans"})},
      {{"flight_time", "REAL"}, Number({"flight_time_s"})},
      {{"path_length", "REAL"}, Number({"path_length_m"})},
      {{"min_clearance", "REAL"}, Number({"min_clearance_m"})},
      {{"world_seed", "INTEGER"}, Number({"world_seed"})},
      {{"run_seed", "INTEGER"}, Number({"run_seed"})},
      {{"run_index", "INTEGER"}, Number({"run_index"})},
  };
  l.progress = {
      {{"time", "REAL"}, Number({"sim_time_s"})},
      {{"iterations", "INTEGER"}, Number({"iterations"})},
      {{"replan_time", "REAL"}, Number({"total_wall_ms"}, 1e-3)},
      {{"map_clearance", "REAL"}, Number({"min_map_clearance_m"})},
      {{"accepted", "BOOLEAN"}, Number({"accepted"})},
  };
  return l;
}

// A solved problem; its seeds are its run record's.
Layout SolvesLayout(const std::vector<std::string>* statuses) {
  Layout l;
  l.run = {
      {{"solved", "BOOLEAN"}, Number({"accepted"})},
      {{"success", "BOOLEAN"}, Number({"ok"})},
      {{"status", "ENUM"}, EnumIndex("status", statuses)},
      {{"time", "REAL"}, Number({"total_ms"}, 1e-3)},
      {{"init_time", "REAL"}, Number({"init_ms"}, 1e-3)},
      {{"opt_time", "REAL"}, Number({"opt_ms"}, 1e-3)},
      {{"iterations", "INTEGER"}, Number({"iterations"})},
      {{"evaluations", "INTEGER"}, Number({"evaluations"})},
      {{"cost", "REAL"}, Number({"cost", "total"})},
      {{"map_clearance", "REAL"}, Number({"min_map_clearance_m"})},
      {{"sim_time", "REAL"}, Number({"sim_time_s"})},
      {{"problem", "INTEGER"}, Number({"index"})},
      {{"world_seed", "INTEGER"}, Number({"world_seed"}, 1.0, true)},
      {{"run_seed", "INTEGER"}, Number({"run_seed"}, 1.0, true)},
  };
  return l;
}

std::vector<std::string> Values(const std::vector<PropertySpec>& specs, const Item& item) {
  std::vector<std::string> out;
  for (const auto& spec : specs) out.push_back(spec.value(item));
  return out;
}

std::vector<std::pair<std::string, std::string>> SettingsOf(const nlohmann::json& record) {
  std::vector<std::pair<std::string, std::string>> s;
  s.emplace_back("initializer", record.value("initializer", ""));
  s.emplace_back("params", record.value("planner_params", nlohmann::json::object()).dump());
  if (record.contains("config")) s.emplace_back("config", record["config"].dump());
  s.emplace_back("config_hash", record.value("config_hash", ""));
  return s;
}

// The runs of a record: the flight itself, or each solved problem.
std::vector<Item> Items(const nlohmann::json& record, bool solves) {
  if (!solves) return {{&record, &record}};
  std::vector<Item> items;
  const auto problems = record.find("problems");
  if (problems == record.end() || !problems->is_array()) return items;
  for (const auto& problem : *problems) items.push_back({&problem, &record});
  return items;
}

double WallSeconds(const Item& item, bool solves) {
  const double ms = solves ? NumberAt(*item.data, {"total_ms"})
                           : NumberAt(*item.data, {"timing_breakdown_ms", "total"});
  return std::isfinite(ms) ? ms * 1e-3 : 0.0;
}

BenchmarkExperiment Experiment(const std::string& sweep, const std::string& scene,
                               const std::vector<const nlohmann::json*>& records, bool solves,
                               const Layout& layout) {
  BenchmarkExperiment e;
  e.name = sweep + "." + scene;
  std::map<std::string, size_t> planner_of;
  for (const auto* record : records) {
    const std::string label = record->value("planner", "");
    auto [it, added] = planner_of.emplace(label, e.planners.size());
    if (added) {
      e.planners.push_back({label, SettingsOf(*record), {}, {}});
      const double limit = NumberAt(*record, {"config", "flight", "timeout_s"});
      if (!solves && std::isfinite(limit)) e.time_limit_s = limit;
    }
    BenchmarkPlanner& planner = e.planners[it->second];
    for (const auto& item : Items(*record, solves)) {
      planner.runs.push_back(Values(layout.run, item));
      std::vector<std::vector<std::string>> samples;
      const auto log = item.data->find("replan_log");
      if (!solves && log != item.data->end() && log->is_array()) {
        for (const auto& replan : *log)
          samples.push_back(Values(layout.progress, {&replan, &replan}));
      }
      planner.progress.push_back(std::move(samples));
      e.total_time_s += WallSeconds(item, solves);
    }
  }
  for (const auto& p : e.planners) e.run_count = std::max(e.run_count, int(p.runs.size()));
  e.setup = "warmstart sweep " + sweep + ", scene " + scene + " (" +
            (solves ? "solves: one run per solved problem" : "flights: one run per flight") +
            "); config hash " + records.front()->value("config_hash", "") +
            "; each planner's initializer, params and config are its plannerConfigs settings";
  return e;
}

}  // namespace

BenchmarkExport BuildBenchmarkExport(const std::vector<nlohmann::json>& runs,
                                     const std::string& version) {
  BenchmarkExport out;
  out.version = version;
  if (runs.empty()) return out;
  const bool solves = runs.front().value("schema", "") == "warmstart.solves/1";
  std::vector<Item> items;
  for (const auto& r : runs) {
    for (const auto& item : Items(r, solves)) items.push_back(item);
  }
  const std::string enum_key = solves ? "status" : "failure_reason";
  out.enums.emplace_back(enum_key, EnumValues(items, enum_key));
  const Layout layout =
      solves ? SolvesLayout(&out.enums.front().second) : FlightLayout(&out.enums.front().second);
  for (const auto& spec : layout.run) out.run_properties.push_back(spec.property);
  if (!solves) {
    for (const auto& spec : layout.progress) out.progress_properties.push_back(spec.property);
  }
  std::vector<std::string> scenes;
  std::map<std::string, std::vector<const nlohmann::json*>> by_scene;
  for (const auto& r : runs) {
    const std::string scene = r.value("scene", "");
    if (!by_scene.count(scene)) scenes.push_back(scene);
    by_scene[scene].push_back(&r);
  }
  const std::string sweep = runs.front().value("sweep", "sweep");
  for (const auto& scene : scenes) {
    out.experiments.push_back(Experiment(sweep, scene, by_scene[scene], solves, layout));
  }
  return out;
}

std::string OmplBenchmarkLog(const BenchmarkExport& data, const BenchmarkExperiment& e) {
  std::ostringstream o;
  o << "warmstart version " << data.version << "\n"
    << "Experiment " << e.name << "\n"
    << "Running on unknown\n"
    << "Starting at unknown\n"
    << "<<<|\n"
    << e.setup << "\n|>>>\n"
    << "<<<|\n|>>>\n"
    << "0 is the random seed\n"
    << Text(e.time_limit_s) << " seconds per run\n"
    << "0 MB per run\n"
    << e.run_count << " runs per planner\n"
    << Text(e.total_time_s) << " seconds spent to collect the data\n"
    << data.enums.size() << " enum types\n";
  for (const auto& [name, values] : data.enums) {
    o << name;
    for (const auto& v : values) o << "|" << v;
    o << "\n";
  }
  o << e.planners.size() << " planners\n";
  for (const auto& p : e.planners) {
    o << p.name << "\n" << p.settings.size() << " common properties\n";
    for (const auto& [key, value] : p.settings) o << key << " = " << value << "\n";
    o << data.run_properties.size() << " properties for each run\n";
    for (const auto& prop : data.run_properties) o << prop.name << " " << prop.type << "\n";
    o << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      for (const auto& v : run) o << v << "; ";
      o << "\n";
    }
    if (!data.progress_properties.empty()) {
      o << data.progress_properties.size() << " progress properties for each run\n";
      for (const auto& prop : data.progress_properties) o << prop.name << " " << prop.type << "\n";
      o << p.progress.size() << " runs\n";
      for (const auto& samples : p.progress) {
        for (const auto& sample : samples) {
          for (const auto& v : sample) o << v << ",";
          o << ";";
        }
        o << "\n";
      }
    }
    o << ".\n";
  }
  return o.str();
}

namespace {

struct Database {
  sqlite3* db = nullptr;
  std::string path;
  ~Database() { sqlite3_close(db); }
  void Exec(const std::string& sql) const {
    char* message = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string what = message ? message : "unknown error";
      sqlite3_free(message);
      throw InputError(path + ": SQLite: " + what + " (in: " + sql.substr(0, 80) + ")");
    }
  }
};

// An INSERT prepared once and run once per row; "" binds NULL, other text lets the column's
// affinity convert it.
class InsertStatement {
 public:
  InsertStatement(const Database& d, const std::string& table,
                  const std::vector<std::string>& columns)
      : d_(d), statement_(nullptr, sqlite3_finalize) {
    std::string sql = "INSERT INTO " + table + " (";
    for (size_t i = 0; i < columns.size(); ++i) sql += (i ? ", " : "") + columns[i];
    sql += ") VALUES (";
    for (size_t i = 0; i < columns.size(); ++i) sql += i ? ", ?" : "?";
    sql += ")";
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(d.db, sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
      throw InputError(d.path + ": SQLite: " + sqlite3_errmsg(d.db));
    }
    statement_.reset(raw);
  }

  // Inserts one row; returns its rowid.
  int64_t Run(const std::vector<std::string>& values) {
    sqlite3_stmt* s = statement_.get();
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    for (size_t i = 0; i < values.size(); ++i) {
      const int index = static_cast<int>(i) + 1;
      if (values[i].empty()) {
        sqlite3_bind_null(s, index);
      } else {
        sqlite3_bind_text(s, index, values[i].c_str(), -1, SQLITE_TRANSIENT);
      }
    }
    if (sqlite3_step(s) != SQLITE_DONE) {
      throw InputError(d_.path + ": SQLite: " + sqlite3_errmsg(d_.db));
    }
    return sqlite3_last_insert_rowid(d_.db);
  }

 private:
  const Database& d_;
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> statement_;
};

std::string ColumnList(const std::vector<BenchmarkProperty>& properties, size_t first) {
  std::string out;
  for (size_t i = first; i < properties.size(); ++i) {
    out += ", " + properties[i].name + " " + properties[i].type;
  }
  return out;
}

void CreateTables(const Database& d, const BenchmarkExport& data) {
  d.Exec(
      "CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), "
      "totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER, version "
      "VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed VARCHAR(24), "
      "setup TEXT)");
  d.Exec(
      "CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) "
      "NOT NULL, settings TEXT)");
  d.Exec(
      "CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY "
      "(name, value))");
  d.Exec(
      "CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, "
      "plannerid INTEGER" +
      ColumnList(data.run_properties, 0) +
      ", FOREIGN KEY(experimentid) REFERENCES experiments(id) ON DELETE CASCADE, FOREIGN "
      "KEY(plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE)");
  // progress: runid, time, then the other progress properties (time is the first of them).
  d.Exec("CREATE TABLE progress (runid INTEGER, time REAL" +
         ColumnList(data.progress_properties, 1) +
         ", PRIMARY KEY (runid, time), FOREIGN KEY(runid) REFERENCES runs(id) ON DELETE "
         "CASCADE)");
}

}  // namespace

void WritePlannerArenaDatabase(const BenchmarkExport& data, const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  Database d;
  d.path = path;
  if (sqlite3_open_v2(path.c_str(), &d.db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    throw InputError(path + ": cannot create the database (" +
                     (d.db ? sqlite3_errmsg(d.db) : "out of memory") + ")");
  }
  d.Exec("BEGIN");
  CreateTables(d, data);
  InsertStatement enums(d, "enums", {"name", "value", "description"});
  for (const auto& [name, values] : data.enums) {
    for (size_t v = 0; v < values.size(); ++v) enums.Run({name, std::to_string(v), values[v]});
  }
  InsertStatement experiments(d, "experiments",
                              {"name", "totaltime", "timelimit", "memorylimit", "runcount",
                               "version", "hostname", "cpuinfo", "date", "seed", "setup"});
  InsertStatement configs(d, "plannerConfigs", {"name", "settings"});
  std::vector<std::string> run_columns = {"experimentid", "plannerid"};
  for (const auto& p : data.run_properties) run_columns.push_back(p.name);
  InsertStatement runs(d, "runs", run_columns);
  std::vector<std::string> progress_columns = {"runid"};
  for (const auto& p : data.progress_properties) progress_columns.push_back(p.name);
  InsertStatement progress(d, "progress", progress_columns);
  std::map<std::pair<std::string, std::string>, int64_t> config_ids;
  for (const auto& e : data.experiments) {
    const int64_t experiment = experiments.Run(
        {e.name, Text(e.total_time_s), Text(e.time_limit_s), "0", std::to_string(e.run_count),
         "warmstart " + data.version, "unknown", "", "unknown", "0", e.setup});
    for (const auto& p : e.planners) {
      std::string settings;  // as ompl_benchmark_statistics.py keeps them: each line, then ';'
      for (const auto& [key, value] : p.settings) settings += key + " = " + value + "\n;";
      auto [it, added] = config_ids.emplace(std::make_pair(p.name, settings), 0);
      if (added) it->second = configs.Run({p.name, settings});
      for (size_t r = 0; r < p.runs.size(); ++r) {
        std::vector<std::string> values = {std::to_string(experiment), std::to_string(it->second)};
        values.insert(values.end(), p.runs[r].begin(), p.runs[r].end());
        const int64_t run = runs.Run(values);
        for (const auto& sample : p.progress[r]) {
          std::vector<std::string> row = {std::to_string(run)};
          row.insert(row.end(), sample.begin(), sample.end());
          progress.Run(row);
        }
      }
    }
  }
  d.Exec("COMMIT");
}

}  // namespace warmstart::reports
