// A node's parameters as one table (name, type, default, allowed range, unit, what it does, and
// where the value goes), ROS-free and header-only: the node reads and checks every parameter from
// it (readTable() below, through walker_ros_utils::ParamChecker, walker_ros_utils/param_checks.h),
// its tests check the shipped YAML file against it, and markdownTable() is the parameter table of
// its README.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace walker_ros_utils {
enum class ParamType { kNumber, kInteger, kBoolean, kText, kChoice };
enum class ParamBound { kClosed, kOpen };

// A row's value as read: the member of its type (text: text and choice rows).
struct ParamValue {
  double number = 0.0;
  int integer = 0;
  bool boolean = false;
  std::string text;
};

// Where a row's value goes in a node's options struct (ParamSpec::to and ParamSpec::set below):
// ParamBindingFor<Options> stores a value read into an Options.
class ParamBinding {
 public:
  virtual ~ParamBinding() = default;
};

template <class Options>
class ParamBindingFor final : public ParamBinding {
 public:
  using Store = std::function<void(const ParamValue&, Options*)>;
  explicit ParamBindingFor(Store store) : store_(std::move(store)) {}
  void store(const ParamValue& value, Options* options) const { store_(value, options); }

 private:
  Store store_;
};

namespace param_table_detail {
template <class T>
struct Identity {
  using type = T;
};
// The field a binding writes: `field` (a pointer to a member of Options, or a function of an
// Options& giving a reference to the field) applied to an Options.
template <class Options, class Field>
using FieldType = std::remove_reference_t<std::invoke_result_t<Field, Options&>>;
}  // namespace param_table_detail

// A choice row's words and the enum value each stands for.
template <class E>
using ChoiceWords =
    std::initializer_list<std::pair<const char*, typename param_table_detail::Identity<E>::type>>;

struct ParamSpec {
  const char* name;  // relative to the node's private namespace, e.g. "calibration/hip_counts"
  ParamType type;
  double default_value;  // number, integer; boolean: 0 or 1
  double lo;             // number, integer
  double hi;
  ParamBound lo_bound;
  ParamBound hi_bound;
  const char* unit;          // number: printed after the range
  const char* default_text;  // text, choice
  const char* choices;       // choice: the allowed words, "a|b|c"
  const char* doc;           // one line: what it does
  // Where readTable() puts the value (to(), set()); null: the node reads the row itself (a hook of
  // readTable(), e.g. a value whose default is another parameter's).
  std::shared_ptr<const ParamBinding> binding;

  // This row bound (a copy), for the table's initializer. Each throws std::logic_error when the
  // field or the setter does not take the row's type (number: a floating-point field; integer: an
  // integral one; boolean: bool; text and choice: std::string), so a table that binds wrongly
  // fails as soon as it is built (its first use: every test of it).
  //   to(&Options::field)              the value as it is
  //   to(&Options::field, scale)       number rows: field = value * scale (the parameter in other
  //                                    units than the field; an integral field gets it rounded)
  //   to(&Options::field, {{"word", E::kValue}, ...})   choice rows: the enum value of each word
  //                                    (every word of the row, no other)
  //   to<Options>([](auto& o) -> auto& { return o.a.b[1]; }, ...)   the same for a field of a
  //                                    member, an element of an array
  //   set<Options>([](T value, Options* o) { ... })     a conversion (T: the row's type: double,
  //                                    int, bool, std::string)
  template <class Options, class Field>
  ParamSpec to(Field field) const;
  template <class Options, class Field>
  ParamSpec to(Field field, double scale) const;
  template <class Options, class Field>
  ParamSpec to(Field field, ChoiceWords<param_table_detail::FieldType<Options, Field>> words) const;
  template <class Options, class T>
  ParamSpec to(T Options::*field) const {
    return to<Options, T Options::*>(field);
  }
  template <class Options, class T>
  ParamSpec to(T Options::*field, double scale) const {
    return to<Options, T Options::*>(field, scale);
  }
  template <class Options, class T>
  ParamSpec to(T Options::*field, ChoiceWords<T> words) const {
    return to<Options, T Options::*>(field, words);
  }
  template <class Options, class Setter>
  ParamSpec set(Setter setter) const;

  bool bound() const { return binding != nullptr; }
  // Bound to a field of an Options (not of another struct).
  template <class Options>
  bool boundTo() const {
    return dynamic_cast<const ParamBindingFor<Options>*>(binding.get()) != nullptr;
  }
};

using ParamTable = std::vector<ParamSpec>;

inline ParamSpec numberParam(const char* name, double default_value, double lo, double hi,
                             const char* unit, const char* doc,
                             ParamBound lo_bound = ParamBound::kClosed,
                             ParamBound hi_bound = ParamBound::kClosed) {
  return {name,   ParamType::kNumber, default_value, lo, hi, lo_bound, hi_bound, unit, "", "", doc,
          nullptr};
}
inline ParamSpec integerParam(const char* name, int default_value, int lo, int hi,
                              const char* doc) {
  ParamSpec s = numberParam(name, default_value, lo, hi, "", doc);
  s.type = ParamType::kInteger;
  return s;
}
inline ParamSpec booleanParam(const char* name, bool default_value, const char* doc) {
  ParamSpec s = numberParam(name, default_value ? 1.0 : 0.0, 0.0, 1.0, "", doc);
  s.type = ParamType::kBoolean;
  return s;
}
inline ParamSpec choiceParam(const char* name, const char* default_value, const char* choices,
                             const char* doc) {
  ParamSpec s = numberParam(name, 0.0, 0.0, 0.0, "", doc);
  s.type = ParamType::kChoice;
  s.default_text = default_value;
  s.choices = choices;
  return s;
}
inline ParamSpec textParam(const char* name, const char* default_value, const char* doc) {
  ParamSpec s = choiceParam(name, default_value, "", doc);
  s.type = ParamType::kText;
  return s;
}

// The entry of `name`; a name the table lacks is a programming error (std::logic_error).
inline const ParamSpec& findParam(const ParamTable& table, const std::string& name) {
  for (const ParamSpec& s : table) {
    if (name == s.name) return s;
  }
  throw std::logic_error("parameter '" + name + "' is not in the node's parameter table");
}

// Numbers and integers: x inside the entry's range (finite); other types: true.
inline bool inRange(const ParamSpec& s, double x) {
  if (s.type != ParamType::kNumber && s.type != ParamType::kInteger) return true;
  if (!std::isfinite(x)) return false;
  const bool above = s.lo_bound == ParamBound::kOpen ? x > s.lo : x >= s.lo;
  const bool below = s.hi_bound == ParamBound::kOpen ? x < s.hi : x <= s.hi;
  return above && below;
}

inline std::vector<std::string> choiceList(const ParamSpec& s) {
  std::vector<std::string> words;
  std::string w;
  for (const char* c = s.choices; *c; ++c) {
    if (*c == '|') {
      words.push_back(w);
      w.clear();
    } else {
      w += *c;
    }
  }
  if (!w.empty() || !words.empty()) words.push_back(w);
  return words;
}

// The range as the error texts print it: "[lo, hi] unit", "(lo, hi]", ...
inline std::string rangeText(double lo, double hi, ParamBound lo_bound, ParamBound hi_bound,
                             const std::string& unit) {
  std::ostringstream s;
  s << (lo_bound == ParamBound::kOpen ? "(" : "[") << lo << ", " << hi
    << (hi_bound == ParamBound::kOpen ? ")" : "]");
  if (!unit.empty()) s << " " << unit;
  return s.str();
}

inline std::string defaultText(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::kNumber: {
      std::ostringstream o;
      o << s.default_value;
      return o.str();
    }
    case ParamType::kInteger:
      return std::to_string(static_cast<long long>(s.default_value));
    case ParamType::kBoolean:
      return s.default_value != 0.0 ? "true" : "false";
    default:
      return std::string("'") + s.default_text + "'";
  }
}

inline std::string allowedText(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::kNumber:
      return rangeText(s.lo, s.hi, s.lo_bound, s.hi_bound, "");
    case ParamType::kInteger:
      return "[" + std::to_string(static_cast<long long>(s.lo)) + ", " +
             std::to_string(static_cast<long long>(s.hi)) + "]";
    case ParamType::kBoolean:
      return "true, false";
    case ParamType::kChoice: {
      std::string r;
      for (const auto& w : choiceList(s)) r += (r.empty() ? "" : ", ") + w;
      return r;
    }
    default:
      return "a string";
  }
}

// The README's table: | name | default | allowed | unit | what it does |, one row per entry.
inline std::string markdownTable(const ParamTable& table) {
  std::string t = "| parameter | default | allowed | unit | what it does |\n";
  t += "|---|---|---|---|---|\n";
  for (const ParamSpec& s : table) {
    t += std::string("| `") + s.name + "` | " + defaultText(s) + " | " + allowedText(s) + " | " +
         s.unit + " | " + s.doc + " |\n";
  }
  return t;
}

// ---- the bindings (ParamSpec::to, ParamSpec::set) and readTable()
namespace param_table_detail {
inline const char* rowType(ParamType t) {
  switch (t) {
    case ParamType::kNumber:
      return "a number";
    case ParamType::kInteger:
      return "an integer";
    case ParamType::kBoolean:
      return "a boolean";
    case ParamType::kText:
      return "a text";
    default:
      return "a choice";
  }
}

[[noreturn]] inline void badBinding(const ParamSpec& s, const std::string& what) {
  throw std::logic_error(std::string("parameter '") + s.name + "' (" + rowType(s.type) + ") " +
                         what);
}

template <class T>
constexpr bool kBindable = std::is_same_v<T, bool> || std::is_same_v<T, std::string> ||
                           std::is_floating_point_v<T> || std::is_integral_v<T>;

// Whether a field of type T holds a value of a row of type t.
template <class T>
bool holds(ParamType t) {
  if constexpr (std::is_same_v<T, bool>) {
    return t == ParamType::kBoolean;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return t == ParamType::kText || t == ParamType::kChoice;
  } else if constexpr (std::is_floating_point_v<T>) {
    return t == ParamType::kNumber;
  } else {
    return t == ParamType::kInteger;
  }
}

template <class T>
T valueAs(const ParamValue& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v.boolean;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return v.text;
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v.number);
  } else {
    return static_cast<T>(v.integer);
  }
}

template <class Options>
ParamSpec boundRow(ParamSpec s, typename ParamBindingFor<Options>::Store store) {
  s.binding = std::make_shared<const ParamBindingFor<Options>>(std::move(store));
  return s;
}

// A setter's value and options types: f(value, options) of a lambda or a function.
template <class A, class O>
struct SetterArgsOf {
  using Value = std::decay_t<A>;
  using OptionsPointer = O;
};
template <class F>
struct SetterArgs : SetterArgs<decltype(&F::operator())> {};
template <class C, class R, class A, class O>
struct SetterArgs<R (C::*)(A, O) const> : SetterArgsOf<A, O> {};
template <class C, class R, class A, class O>
struct SetterArgs<R (C::*)(A, O)> : SetterArgsOf<A, O> {};
template <class R, class A, class O>
struct SetterArgs<R (*)(A, O)> : SetterArgsOf<A, O> {};
}  // namespace param_table_detail

template <class Options, class Field>
ParamSpec ParamSpec::to(Field field) const {
  using T = param_table_detail::FieldType<Options, Field>;
  static_assert(param_table_detail::kBindable<T>,
                "a row binds to a bool, a std::string, a floating-point or an integral field; an "
                "enum takes the words of a choice row (to(field, {{\"word\", value}, ...}))");
  if (!param_table_detail::holds<T>(type))
    param_table_detail::badBinding(*this, "is bound to a field of another type");
  return param_table_detail::boundRow<Options>(*this, [field](const ParamValue& v, Options* o) {
    std::invoke(field, *o) = param_table_detail::valueAs<T>(v);
  });
}

template <class Options, class Field>
ParamSpec ParamSpec::to(Field field, double scale) const {
  using T = param_table_detail::FieldType<Options, Field>;
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                "a scaled row binds to a floating-point or an integral field");
  if (type != ParamType::kNumber)
    param_table_detail::badBinding(*this, "is scaled, which only a number row can be");
  return param_table_detail::boundRow<Options>(
      *this, [field, scale](const ParamValue& v, Options* o) {
        const double x = v.number * scale;
        if constexpr (std::is_integral_v<T>)
          std::invoke(field, *o) = static_cast<T>(std::llround(x));
        else
          std::invoke(field, *o) = static_cast<T>(x);
      });
}

template <class Options, class Field>
ParamSpec ParamSpec::to(Field field,
                        ChoiceWords<param_table_detail::FieldType<Options, Field>> words) const {
  using E = param_table_detail::FieldType<Options, Field>;
  if (type != ParamType::kChoice)
    param_table_detail::badBinding(*this, "maps words to values, which only a choice row does");
  std::vector<std::pair<std::string, E>> values;
  for (const auto& w : words) values.emplace_back(w.first, w.second);
  const std::vector<std::string> allowed = choiceList(*this);
  for (const auto& w : allowed) {
    std::size_t n = 0;
    for (const auto& v : values) n += v.first == w ? 1 : 0;
    if (n != 1)
      param_table_detail::badBinding(*this, (n == 0 ? "has no value for its word '"
                                                    : "has more than one value for its word '") +
                                                w + "'");
  }
  for (const auto& v : values) {
    bool found = false;
    for (const auto& w : allowed) found = found || w == v.first;
    if (!found)
      param_table_detail::badBinding(*this, "maps '" + v.first + "', not one of its words");
  }
  const std::string name_text = name;
  return param_table_detail::boundRow<Options>(
      *this, [field, values, name_text](const ParamValue& v, Options* o) {
        for (const auto& w : values) {
          if (w.first == v.text) {
            std::invoke(field, *o) = w.second;
            return;
          }
        }
        throw std::logic_error("parameter '" + name_text + "' read as '" + v.text +
                               "', which is not one of its words");
      });
}

template <class Options, class Setter>
ParamSpec ParamSpec::set(Setter setter) const {
  using Args = param_table_detail::SetterArgs<Setter>;
  using Value = typename Args::Value;
  static_assert(std::is_same_v<typename Args::OptionsPointer, Options*>,
                "a setter takes (value, Options*)");
  static_assert(std::is_same_v<Value, double> || std::is_same_v<Value, int> ||
                    std::is_same_v<Value, bool> || std::is_same_v<Value, std::string>,
                "a setter takes the row's value: double, int, bool or std::string");
  if (!param_table_detail::holds<Value>(type))
    param_table_detail::badBinding(*this, "has a setter of another type");
  return param_table_detail::boundRow<Options>(*this, [setter](const ParamValue& v, Options* o) {
    setter(param_table_detail::valueAs<Value>(v), o);
  });
}

// Code a node runs right after it reads a row (readTable): a check across the rows read so far
// (a function of nothing), or the reading of a row without a binding (a function of the row).
class ParamHook {
 public:
  template <class F, std::enable_if_t<std::is_invocable_v<F&, const ParamSpec&>, int> = 0>
  ParamHook(F f) : f_(std::move(f)) {}  // NOLINT: implicit, for the map's initializer
  template <class F,
            std::enable_if_t<!std::is_invocable_v<F&, const ParamSpec&> && std::is_invocable_v<F&>,
                             int> = 0>
  ParamHook(F f)  // NOLINT: implicit, for the map's initializer
      : f_([f = std::move(f)](const ParamSpec&) mutable { f(); }) {}
  void operator()(const ParamSpec& spec) const { f_(spec); }

 private:
  std::function<void(const ParamSpec&)> f_;
};
// The hooks of a table, by the name of the row each follows.
using ParamHooks = std::map<std::string, ParamHook>;

// One row's value, read by `checker` (a ParamChecker: its name, default and range) by its type.
template <class Checker>
ParamValue readValue(Checker& checker, const ParamSpec& spec) {
  ParamValue v;
  switch (spec.type) {
    case ParamType::kNumber:
      v.number = checker.number(spec);
      break;
    case ParamType::kInteger:
      v.integer = checker.integer(spec);
      break;
    case ParamType::kBoolean:
      v.boolean = checker.boolean(spec);
      break;
    case ParamType::kText:
      v.text = checker.text(spec);
      break;
    case ParamType::kChoice:
      v.text = checker.choice(spec);
      break;
  }
  return v;
}

// Reads every row of `table` in the table's order (so its errors come in that order): a bound row
// into *options through `checker`, then the row's hook, if it has one. A row without a binding
// must have a hook (which reads it), a hook must name a row of the table, and a row must be bound
// to an Options: std::logic_error otherwise (a programming error, before anything is read).
template <class Checker, class Options>
void readTable(Checker& checker, const ParamTable& table, Options* options,
               const ParamHooks& hooks = {}) {
  for (const auto& h : hooks) (void)findParam(table, h.first);
  for (const ParamSpec& spec : table) {
    if (spec.bound() && !spec.boundTo<Options>())
      throw std::logic_error(std::string("parameter '") + spec.name +
                             "' is bound to another struct than the one read");
    if (!spec.bound() && !hooks.count(spec.name))
      throw std::logic_error(std::string("parameter '") + spec.name +
                             "' has no binding and no hook that reads it");
  }
  for (const ParamSpec& spec : table) {
    if (spec.bound()) {
      static_cast<const ParamBindingFor<Options>&>(*spec.binding)
          .store(readValue(checker, spec), options);
    }
    const auto hook = hooks.find(spec.name);
    if (hook != hooks.end()) hook->second(spec);
  }
}

}  // namespace walker_ros_utils
