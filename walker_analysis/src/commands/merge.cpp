// merge: the --json outputs of `--shard i/n` runs of one sweep, basin or bifurcation joined into
// the one result of the whole grid (rows in the unsharded order), refusing duplicate, missing and
// foreign shards.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "command_parts.h"
#include "walker_analysis/gait_statistics.h"
#include "walker_analysis/provenance.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
// The commands whose shards merge, and the table of each.
const char* shardTable(const std::string& command) {
  if (command == "sweep") return "points";
  if (command == "basin") return "cells";
  if (command == "bifurcation") return "orbit";
  return nullptr;
}

struct ShardOutput {
  std::string file;
  Value json;
  std::string command;
  std::vector<std::string> options;  // the command line without the program, the command and
                                     // what does not change the result
  Shard shard;
};

[[noreturn]] void refuse(const std::string& file, const std::string& why) {
  throw UsageError(file + ": " + why);
}

// The options of a shard's run that do not change its rows: the shard, the threads, the
// progress bar and the output format.
std::vector<std::string> resultOptions(const Value& argv, const std::string& file) {
  std::vector<std::string> out;
  for (size_t i = 2; i < argv.size(); ++i) {
    if (!argv[i].isString()) refuse(file, "provenance.command_line holds a non-string");
    const std::string a = argv[i].asString();
    if (a == "--json" || a == "--csv" || a == "--no-header" || a == "--progress" ||
        a == "--no-progress" || a.rfind("--shard=", 0) == 0 || a.rfind("--threads=", 0) == 0)
      continue;
    if (a == "--shard" || a == "--threads") {
      ++i;
      continue;
    }
    out.push_back(a);
  }
  return out;
}

ShardOutput readShard(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(file, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  ShardOutput s;
  s.file = file;
  try {
    s.json = parseJson(text.str());
  } catch (const JsonError& e) {
    refuse(file, std::string("not the JSON of a walker_analysis run (") + e.what() + ")");
  }
  if (!s.json.isObject()) refuse(file, "not a JSON object");
  if (s.json.has("error")) refuse(file, "the output of a failed run: " + toJson(s.json["error"]));
  if (!s.json.has("provenance") || !s.json["provenance"].isObject() ||
      !s.json["provenance"].has("command_line") ||
      !s.json["provenance"]["command_line"].isArray() ||
      s.json["provenance"]["command_line"].size() < 2)
    refuse(file,
           "has no provenance.command_line (not a walker_analysis --json output, or one "
           "from before provenance): rerun the shard");
  const Value& argv = s.json["provenance"]["command_line"];
  s.command = argv[1].isString() ? argv[1].asString() : "";
  if (!shardTable(s.command))
    refuse(file, "a '" + s.command + "' output: only sweep, basin and bifurcation shards merge");
  if (!s.json.has("shard") || !s.json["shard"].isString()) refuse(file, "has no \"shard\"");
  try {
    s.shard = parseShard(s.json["shard"].asString());
  } catch (const std::invalid_argument&) {
    refuse(file, "its \"shard\" " + s.json["shard"].asString() + " is not I/N");
  }
  if (!s.json.has(shardTable(s.command)) || !s.json[shardTable(s.command)].isArray())
    refuse(file, std::string("has no table \"") + shardTable(s.command) + "\"");
  s.options = resultOptions(argv, file);
  return s;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

// Every shard of one run, once each: the same command, options, version and commit, the same N,
// indices 0..N-1. Returns them in shard order.
std::vector<ShardOutput> checkedShards(std::vector<ShardOutput> shards) {
  const ShardOutput& first = shards.front();
  for (const ShardOutput& s : shards) {
    if (s.command != first.command || s.options != first.options)
      refuse(s.file, "not a shard of the run of " + first.file + " ('" + s.command + " " +
                         joined(s.options) + "' against '" + first.command + " " +
                         joined(first.options) + "')");
    for (const char* key : {"version", "git_commit"}) {
      const Value& a = s.json["provenance"];
      const Value& b = first.json["provenance"];
      if (!a.has(key) || !b.has(key) || toJson(a[key]) != toJson(b[key]))
        refuse(s.file, std::string("made by another build than ") + first.file + " (" + key + " " +
                           (a.has(key) ? toJson(a[key]) : "none") + " against " +
                           (b.has(key) ? toJson(b[key]) : "none") + ")");
    }
    if (s.shard.count != first.shard.count)
      refuse(s.file, "shard " + shardText(s.shard) + " of another split than " + first.file +
                         "'s " + shardText(first.shard));
  }
  std::vector<const ShardOutput*> by_index(first.shard.count, nullptr);
  for (const ShardOutput& s : shards) {
    if (by_index[s.shard.index])
      refuse(s.file, "shard " + shardText(s.shard) + " given twice (also " +
                         by_index[s.shard.index]->file + ")");
    by_index[s.shard.index] = &s;
  }
  std::string missing;
  for (size_t i = 0; i < by_index.size(); ++i)
    if (!by_index[i]) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw UsageError(
        "missing shard" + std::string(missing.find(',') == std::string::npos ? " " : "s ") +
        missing + " of " + std::to_string(first.shard.count) + " (the run of " + first.file + ")");
  std::sort(shards.begin(), shards.end(), [](const ShardOutput& a, const ShardOutput& b) {
    return a.shard.index < b.shard.index;
  });
  return shards;
}

// A cell read back: JSON's null is a NaN (what the run wrote as null, but for a missing value).
Value cell(const Value& v) { return v.isNull() ? Value(kNotANumber) : v; }

// The stability of the merged sweep's rows, as stabilityChanges() gives it for the run's points.
void sweepStability(const Table& t, const std::string& param, Value* summary) {
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(t.columns.begin(), t.columns.end(), name) -
                               t.columns.begin());
  };
  const size_t value = column(param), found = column("found"), stable = column("stable"),
               stability = column("stability");
  if (value >= t.columns.size() || found >= t.columns.size() || stable >= t.columns.size() ||
      stability >= t.columns.size())
    throw std::runtime_error("the sweep's rows lack " + param + ", found, stable or stability");
  std::vector<SweepPoint> points;
  for (const auto& row : t.rows) {
    SweepPoint pt;
    pt.value = row[value].asNumber();
    pt.gait.found = row[found].asBool();
    const std::string name = row[stability].asString();
    pt.gait.has_multipliers = name != "not found";
    pt.gait.stable = row[stable].asBool();
    for (const Stability s :
         {Stability::kStable, Stability::kFlip, Stability::kFold, Stability::kNeimarkSacker})
      if (name == stabilityName(s)) pt.gait.stability = s;
    points.push_back(pt);
  }
  const StabilityChanges changes = stabilityChanges(points);
  Value intervals = Value::array();
  for (const auto& interval : changes.stable_intervals)
    intervals.push(Value(Value::Array{Value(interval.first), Value(interval.second)}));
  Value transitions = Value::array();
  for (const StateTransition& tr : changes.transitions) {
    Value v = Value::object();
    v.set("between", Value(Value::Array{Value(tr.before), Value(tr.after)}));
    v.set("from", tr.from);
    v.set("to", tr.to);
    transitions.push(v);
  }
  summary->set("stable_intervals", intervals);
  summary->set("transitions", transitions);
}

void basinCounts(const Table& t, Value* summary) {
  const auto at = [&](const std::string& name) {
    return static_cast<size_t>(std::find(t.columns.begin(), t.columns.end(), name) -
                               t.columns.begin());
  };
  std::map<std::string, int> counts;
  int converged = 0;
  for (const auto& row : t.rows) {
    ++counts[row[at("outcome")].asString()];
    converged += row[at("converged")].asBool() ? 1 : 0;
  }
  summary->set("cells", t.rows.size());
  summary->set("converged_fraction",
               t.rows.empty() ? 0.0 : static_cast<double>(converged) / t.rows.size());
  Value outcome = Value::object();
  for (const auto& kv : counts) outcome.set(kv.first, kv.second);
  summary->set("outcomes", outcome);
}
}  // namespace

void mergeOptions(OptionParser& p) {
  p.positionals("FILE...",
                "the --json outputs of every --shard i/n run of one sweep, basin or "
                "bifurcation (any order)");
  addOutputOptions(p);
}

Report merge(const OptionParser& p) {
  const std::vector<std::string>& files = p.positionalArgs();
  if (files.empty())
    throw UsageError("give the --json outputs of the shards (walker_analysis merge FILE...)");
  std::vector<ShardOutput> read;
  for (const std::string& f : files) read.push_back(readShard(f));
  const std::vector<ShardOutput> shards = checkedShards(std::move(read));
  const std::string command = shards.front().command;
  const std::string table_name = shardTable(command);

  Table t(table_name, {});
  double elapsed = 0.0;
  Value merged_from = Value::array();
  Value per_k = Value::array();
  double last_index = -1.0;
  for (const ShardOutput& s : shards) {
    const Value& rows = s.json[table_name];
    for (size_t i = 0; i < rows.size(); ++i) {
      const Value& row = rows[i];
      if (!row.isObject()) refuse(s.file, "a row of \"" + table_name + "\" is not an object");
      if (t.columns.empty())
        for (const auto& kv : row.asObject()) t.columns.push_back(kv.first);
      std::vector<Value> cells;
      for (const auto& kv : row.asObject()) cells.push_back(cell(kv.second));
      if (cells.size() != t.columns.size())
        refuse(s.file, "its rows have other columns than the shards before it");
      for (size_t c = 0; c < cells.size(); ++c)
        if (row.asObject()[c].first != t.columns[c])
          refuse(s.file, "its rows have other columns than the shards before it");
      // The grid's index: in order, no point twice, none left out.
      const double index = row.has("index") ? row["index"].asNumber() : kNotANumber;
      if (!(index == last_index + 1 || (index == last_index && !t.rows.empty())))
        refuse(s.file, "row index " + formatNumber(index) + " after " + formatNumber(last_index) +
                           ": the shards do not join into one grid");
      last_index = index;
      t.add(std::move(cells));
    }
    if (s.json.has("elapsed_s") && s.json["elapsed_s"].isNumber())
      elapsed += s.json["elapsed_s"].asNumber();
    if (s.json.has("per_k") && s.json["per_k"].isArray())
      for (const Value& v : s.json["per_k"].asArray()) per_k.push(v);
    Value from = Value::object();
    from.set("file", s.file);
    from.set("shard", shardText(s.shard));
    from.set("provenance", s.json["provenance"]);
    merged_from.push(from);
    for (const Value& u : s.json["provenance"].has("urdfs")
                              ? s.json["provenance"]["urdfs"].asArray()
                              : Value::Array{})
      if (u.isObject() && u.has("path") && u.has("sha256"))
        recordUrdfHash(u["path"].asString(), u["sha256"].asString());
  }

  Report r;
  r.title = "Merged " + command + " (" + std::to_string(shards.size()) + " shards)";
  // Shard 0's summary, what depends on the whole grid recomputed from the merged rows.
  for (const auto& kv : shards.front().json.asObject())
    if (kv.first != table_name && kv.first != "provenance") r.summary.set(kv.first, kv.second);
  r.summary.set("shard", "0/1");
  r.summary.set("merged_shards", shards.size());
  if (command == "sweep") {
    r.summary.set("points", t.rows.size());
    sweepStability(t, r.summary["param"].asString(), &r.summary);
  } else if (command == "basin")
    basinCounts(t, &r.summary);
  else
    r.summary.set("per_k", per_k);
  r.summary.set("elapsed_s", elapsed);  // the shards' summed
  r.summary.set("merged_from", merged_from);
  t.bulk = command == "basin" && t.rows.size() > 200;
  r.tables.push_back(std::move(t));
  r.csv_table = table_name;
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim
