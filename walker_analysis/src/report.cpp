#include "walker_analysis/report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace walker_sim {
namespace analysis {
Value Value::numbers(const std::vector<double>& xs) {
  Value v = array();
  for (double x : xs) v.push(x);
  return v;
}

bool Value::asBool() const {
  if (type_ != Type::kBool) throw JsonError("value is not a bool");
  return bool_;
}

double Value::asNumber() const {
  if (type_ == Type::kNull) return std::nan("");
  if (type_ != Type::kNumber) throw JsonError("value is not a number");
  return number_;
}

const std::string& Value::asString() const {
  if (type_ != Type::kString) throw JsonError("value is not a string");
  return string_;
}

const Value::Array& Value::asArray() const {
  if (type_ != Type::kArray) throw JsonError("value is not an array");
  return array_;
}

const Value::Object& Value::asObject() const {
  if (type_ != Type::kObject) throw JsonError("value is not an object");
  return object_;
}

Value& Value::set(const std::string& key, Value v) {
  if (type_ == Type::kNull) type_ = Type::kObject;
  if (type_ != Type::kObject) throw JsonError("set on a value that is not an object");
  for (auto& kv : object_)
    if (kv.first == key) {
      kv.second = std::move(v);
      return kv.second;
    }
  object_.emplace_back(key, std::move(v));
  return object_.back().second;
}

bool Value::has(const std::string& key) const {
  if (type_ != Type::kObject) return false;
  for (const auto& kv : object_)
    if (kv.first == key) return true;
  return false;
}

const Value& Value::operator[](const std::string& key) const {
  for (const auto& kv : asObject())
    if (kv.first == key) return kv.second;
  throw JsonError("no key '" + key + "'");
}

Value& Value::push(Value v) {
  if (type_ == Type::kNull) type_ = Type::kArray;
  if (type_ != Type::kArray) throw JsonError("push on a value that is not an array");
  array_.push_back(std::move(v));
  return array_.back();
}

const Value& Value::operator[](size_t i) const {
  const Array& a = asArray();
  if (i >= a.size()) throw JsonError("index out of range");
  return a[i];
}

size_t Value::size() const {
  if (type_ == Type::kArray) return array_.size();
  if (type_ == Type::kObject) return object_.size();
  return 0;
}

void Table::add(std::vector<Value> row) {
  if (row.size() != columns.size())
    throw std::logic_error("table '" + name + "': row has " + std::to_string(row.size()) +
                           " cells for " + std::to_string(columns.size()) + " columns");
  if (rows.size() >= kMaxTableRows)
    throw std::length_error("table '" + name + "' would have more than " +
                            std::to_string(kMaxTableRows) +
                            " rows, the most one run holds in memory: ask for fewer points");
  rows.push_back(std::move(row));
}

Table& Report::table(const std::string& name) {
  for (Table& t : tables)
    if (t.name == name) return t;
  throw std::logic_error("report has no table '" + name + "'");
}

std::string formatNumber(double x, int significant) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == std::floor(x) && std::abs(x) < 1e15) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.0f", x);
    return buffer;
  }
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*g", significant, x);
  return buffer;
}

namespace {
// A Value as nlohmann-json's (objects in their order; a whole number below 2^53 as an integer, a
// non-finite one as null, every other number as the shortest text that reads back to it).
nlohmann::ordered_json toNlohmann(const Value& v) {
  switch (v.type()) {
    case Value::Type::kNull:
      return nullptr;
    case Value::Type::kBool:
      return v.asBool();
    case Value::Type::kNumber: {
      const double x = v.asNumber();
      if (!std::isfinite(x)) return nullptr;
      if (x == std::floor(x) && std::abs(x) < 9007199254740992.0)
        return static_cast<std::int64_t>(x);
      return x;
    }
    case Value::Type::kString:
      return v.asString();
    case Value::Type::kArray: {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const Value& e : v.asArray()) a.push_back(toNlohmann(e));
      return a;
    }
    case Value::Type::kObject: {
      nlohmann::ordered_json o = nlohmann::ordered_json::object();
      for (const auto& kv : v.asObject()) o[kv.first] = toNlohmann(kv.second);
      return o;
    }
  }
  return nullptr;
}

std::string cellText(const Value& v) {
  switch (v.type()) {
    case Value::Type::kNull:
      return "";
    case Value::Type::kBool:
      return v.asBool() ? "true" : "false";
    case Value::Type::kNumber:
      return formatNumber(v.asNumber(), 8);
    case Value::Type::kString:
      return v.asString();
    default:
      return toJson(v);
  }
}

std::string csvCell(const Value& v) {
  std::string s;
  if (v.isNumber())
    s = formatNumber(v.asNumber(), 12);
  else
    s = cellText(v);
  if (s.find_first_of(",\"\n") != std::string::npos) {
    std::string quoted = "\"";
    for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  }
  return s;
}

void flatten(const std::string& prefix, const Value& v, std::vector<std::string>* keys,
             std::vector<Value>* values) {
  if (v.isObject()) {
    for (const auto& kv : v.asObject())
      flatten(prefix.empty() ? kv.first : prefix + "." + kv.first, kv.second, keys, values);
    return;
  }
  if (v.isArray()) {
    for (size_t i = 0; i < v.size(); ++i)
      flatten(prefix + "." + std::to_string(i), v[i], keys, values);
    return;
  }
  keys->push_back(prefix);
  values->push_back(v);
}

void writeSummaryText(std::ostream& out, const Value& v, int depth) {
  size_t width = 0;
  for (const auto& kv : v.asObject()) width = std::max(width, kv.first.size());
  for (const auto& kv : v.asObject()) {
    out << std::string(static_cast<size_t>(2 * depth), ' ') << kv.first
        << std::string(width - kv.first.size() + 2, ' ');
    // A quantity ({value, unit, source}: the model block's parameters) on one line.
    if (kv.second.isObject() && kv.second.size() == 3 && kv.second.has("value") &&
        kv.second.has("unit") && kv.second.has("source")) {
      const std::string unit = kv.second["unit"].asString();
      out << cellText(kv.second["value"]) << (unit.empty() ? "" : " " + unit) << " ("
          << kv.second["source"].asString() << ")\n";
      continue;
    }
    if (kv.second.isObject()) {
      out << '\n';
      writeSummaryText(out, kv.second, depth + 1);
      continue;
    }
    if (kv.second.isArray()) {
      bool simple = true;
      for (const Value& e : kv.second.asArray()) simple = simple && !e.isArray() && !e.isObject();
      if (simple) {
        out << '[';
        for (size_t i = 0; i < kv.second.size(); ++i)
          out << (i ? ", " : "") << cellText(kv.second[i]);
        out << "]\n";
      } else
        out << toJson(kv.second) << '\n';
      continue;
    }
    out << cellText(kv.second) << '\n';
  }
}
}  // namespace

std::string toJson(const Value& value, int indent) {
  // Bytes that are not UTF-8 (a path, a URDF's text in an error) are replaced, never thrown on.
  return toNlohmann(value).dump(indent, ' ', false,
                                nlohmann::ordered_json::error_handler_t::replace);
}

std::string renderJson(const Report& report) {
  Value all = report.summary;
  for (const Table& t : report.tables) {
    Value rows = Value::array();
    for (const auto& row : t.rows) {
      Value o = Value::object();
      for (size_t c = 0; c < t.columns.size(); ++c) o.set(t.columns[c], row[c]);
      rows.push(std::move(o));
    }
    all.set(t.name, std::move(rows));
  }
  if (!report.provenance.isNull()) all.set("provenance", report.provenance);
  return toJson(all, 2) + "\n";
}

std::string renderCsv(const Report& report, bool header) {
  std::ostringstream out;
  if (!report.csv_table.empty()) {
    for (const Table& t : report.tables) {
      if (t.name != report.csv_table) continue;
      if (header)
        for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << t.columns[c];
      if (header) out << '\n';
      for (const auto& row : t.rows) {
        for (size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csvCell(row[c]);
        out << '\n';
      }
      return out.str();
    }
    throw std::logic_error("report has no table '" + report.csv_table + "'");
  }
  std::vector<std::string> keys;
  std::vector<Value> values;
  flatten("", report.summary, &keys, &values);
  if (header) {
    for (size_t i = 0; i < keys.size(); ++i) out << (i ? "," : "") << keys[i];
    out << '\n';
  }
  for (size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << csvCell(values[i]);
  out << '\n';
  return out.str();
}

std::string renderText(const Report& report) {
  std::ostringstream out;
  if (!report.title.empty())
    out << report.title << "\n" << std::string(report.title.size(), '=') << "\n";
  writeSummaryText(out, report.summary, 0);
  for (const Table& t : report.tables) {
    out << "\n" << t.name << " (" << t.rows.size() << " rows)\n";
    if (t.bulk) {
      out << "  (print it with --csv, or with everything else with --json)\n";
      continue;
    }
    std::vector<size_t> width(t.columns.size());
    std::vector<std::vector<std::string>> cells;
    for (size_t c = 0; c < t.columns.size(); ++c) width[c] = t.columns[c].size();
    for (const auto& row : t.rows) {
      std::vector<std::string> line;
      for (size_t c = 0; c < row.size(); ++c) {
        line.push_back(cellText(row[c]));
        width[c] = std::max(width[c], line.back().size());
      }
      cells.push_back(std::move(line));
    }
    for (size_t c = 0; c < t.columns.size(); ++c)
      out << (c ? "  " : "") << std::string(width[c] - t.columns[c].size(), ' ') << t.columns[c];
    out << '\n';
    for (const auto& line : cells) {
      for (size_t c = 0; c < line.size(); ++c)
        out << (c ? "  " : "") << std::string(width[c] - line[c].size(), ' ') << line[c];
      out << '\n';
    }
  }
  return out.str();
}

std::string render(const Report& report, Format format, bool csv_header) {
  switch (format) {
    case Format::kJson:
      return renderJson(report);
    case Format::kCsv:
      return renderCsv(report, csv_header);
    case Format::kText:
      break;
  }
  return renderText(report);
}

// ---- parser: nlohmann-json's, read into Values (numbers as doubles, objects in their order)
namespace {
Value fromJson(const nlohmann::ordered_json& j) {
  using Type = nlohmann::ordered_json::value_t;
  switch (j.type()) {
    case Type::null:
      return Value();
    case Type::boolean:
      return Value(j.get<bool>());
    case Type::number_integer:
    case Type::number_unsigned:
    case Type::number_float:
      return Value(j.get<double>());
    case Type::string:
      return Value(j.get<std::string>());
    case Type::array: {
      Value a = Value::array();
      for (const auto& e : j) a.push(fromJson(e));
      return a;
    }
    case Type::object: {
      Value o = Value::object();
      for (const auto& kv : j.items()) o.set(kv.key(), fromJson(kv.value()));
      return o;
    }
    default:
      throw JsonError("JSON: not a JSON value");
  }
}
}  // namespace

Value parseJson(const std::string& text) {
  try {
    return fromJson(nlohmann::ordered_json::parse(text));
  } catch (const nlohmann::ordered_json::parse_error& e) {
    throw JsonError(std::string("JSON: ") + e.what());
  }
}

}  // namespace analysis
}  // namespace walker_sim
