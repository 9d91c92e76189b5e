// One result structure for every subcommand of walker_analysis, and its three renderings: a
// readable table (default), one JSON object (--json) and CSV (--csv). A Report is an ordered
// summary object plus named tables; JSON puts the tables in the object under their names, CSV
// prints the report's primary table (or the flattened summary as one row when it has none).
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace walker_sim {
namespace analysis {
class Value {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  using Array = std::vector<Value>;
  using Object = std::vector<std::pair<std::string, Value>>;  // keeps insertion order

  Value() = default;
  Value(std::nullptr_t) {}
  Value(bool b) : type_(Type::kBool), bool_(b) {}
  Value(double x) : type_(Type::kNumber), number_(x) {}
  Value(int x) : type_(Type::kNumber), number_(x) {}
  Value(long x) : type_(Type::kNumber), number_(static_cast<double>(x)) {}
  Value(unsigned long x) : type_(Type::kNumber), number_(static_cast<double>(x)) {}
  Value(const char* s) : type_(Type::kString), string_(s) {}
  Value(std::string s) : type_(Type::kString), string_(std::move(s)) {}
  Value(Array a) : type_(Type::kArray), array_(std::move(a)) {}
  static Value object() {
    Value v;
    v.type_ = Type::kObject;
    return v;
  }
  static Value array() {
    Value v;
    v.type_ = Type::kArray;
    return v;
  }
  static Value numbers(const std::vector<double>& xs);

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::kNull; }
  bool isNumber() const { return type_ == Type::kNumber; }
  bool isString() const { return type_ == Type::kString; }
  bool isBool() const { return type_ == Type::kBool; }
  bool isArray() const { return type_ == Type::kArray; }
  bool isObject() const { return type_ == Type::kObject; }

  bool asBool() const;
  double asNumber() const;  // null reads as NaN (JSON has no NaN)
  const std::string& asString() const;
  const Array& asArray() const;
  const Object& asObject() const;

  // Objects: set (replaces) and look up.
  Value& set(const std::string& key, Value v);
  bool has(const std::string& key) const;
  const Value& operator[](const std::string& key) const;  // throws if absent
  // Arrays.
  Value& push(Value v);
  const Value& operator[](size_t i) const;
  size_t size() const;

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  Array array_;
  Object object_;
};

// The most rows one table holds: a run keeps every row in memory until it prints them
// (~1.5-8 kB each with the rendered text), so 10^6 stay under ~8 GB. The commands refuse bigger
// grids up front; add() throws std::length_error past it, for whatever they cannot foresee.
constexpr std::size_t kMaxTableRows = 1000000;

struct Table {
  std::string name;
  std::vector<std::string> columns;
  std::vector<std::vector<Value>> rows;
  bool bulk = false;  // a long time history: the text rendering shows only its size

  Table() = default;
  Table(std::string table_name, std::vector<std::string> column_names)
      : name(std::move(table_name)), columns(std::move(column_names)) {}
  void add(std::vector<Value> row);  // throws std::length_error beyond kMaxTableRows rows
};

struct Report {
  std::string title;
  Value summary = Value::object();
  std::vector<Table> tables;
  std::string csv_table;  // the table --csv prints; empty: the summary as one row
  // Where the result came from (provenance.h; runCommand sets it): the JSON's last key
  // "provenance", in neither the table nor the CSV.
  Value provenance;

  Table& table(const std::string& name);  // throws if absent
};

enum class Format { kText, kJson, kCsv };

std::string renderText(const Report& report);
std::string renderJson(const Report& report);
std::string renderCsv(const Report& report, bool header = true);
std::string render(const Report& report, Format format, bool csv_header = true);

// A Value as JSON text, written by nlohmann-json (indent < 0: on one line): numbers as the shortest
// text that reads back to the same double (a whole number below 2^53 without a fraction), NaN and
// infinities as null, objects in their order, bytes that are not UTF-8 replaced.
std::string toJson(const Value& value, int indent = -1);
// Reads JSON (RFC 8259, nlohmann-json's parser) into a Value: numbers become doubles, objects
// keep their order (a repeated key: the last value, at the first place). For tests and for
// reading results back.
Value parseJson(const std::string& text);

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Number formatting shared by the renderers: up to 10 significant digits, "nan"/"inf" in text.
std::string formatNumber(double x, int significant = 10);

}  // namespace analysis
}  // namespace walker_sim
