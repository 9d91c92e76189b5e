#include "walker_analysis/cli.h"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

namespace walker_sim {
namespace analysis {
namespace {
bool isDigit(char c) { return c >= '0' && c <= '9'; }

// The position after the digits from i.
size_t digits(const std::string& t, size_t i) {
  while (i < t.size() && isDigit(t[i])) ++i;
  return i;
}

// from_chars takes no '+'.
const char* afterPlus(const std::string& t) { return t.data() + (!t.empty() && t[0] == '+'); }
}  // namespace

NumberParse parseDecimal(const std::string& t, double* x) {
  size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const size_t int_end = digits(t, i);
  size_t end = int_end;
  size_t fraction = 0;
  if (end < t.size() && t[end] == '.') {
    const size_t fraction_end = digits(t, end + 1);
    fraction = fraction_end - end - 1;
    end = fraction_end;
  }
  if (int_end == i && fraction == 0) return NumberParse::kMalformed;  // no digit at all
  if (end < t.size() && (t[end] == 'e' || t[end] == 'E')) {
    size_t e = end + 1;
    if (e < t.size() && (t[e] == '+' || t[e] == '-')) ++e;
    const size_t exponent_end = digits(t, e);
    if (exponent_end == e) return NumberParse::kMalformed;
    end = exponent_end;
  }
  if (end != t.size()) return NumberParse::kMalformed;  // hex, "nan", "inf", "1e3x", spaces
  const auto r = std::from_chars(afterPlus(t), t.data() + t.size(), *x);
  if (r.ec == std::errc::result_out_of_range) return NumberParse::kOutOfRange;
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return NumberParse::kMalformed;
  return std::isfinite(*x) ? NumberParse::kOk : NumberParse::kOutOfRange;
}

NumberParse parseDecimalInteger(const std::string& t, long* x) {
  size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  if (digits(t, i) == i || digits(t, i) != t.size()) return NumberParse::kMalformed;
  const auto r = std::from_chars(afterPlus(t), t.data() + t.size(), *x);
  if (r.ec == std::errc::result_out_of_range) return NumberParse::kOutOfRange;
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return NumberParse::kMalformed;
  return NumberParse::kOk;
}

OptionParser::OptionParser(std::string program, std::string command, std::string summary)
    : program_(std::move(program)), command_(std::move(command)), summary_(std::move(summary)) {}

void OptionParser::add(const std::string& name, const std::string& metavar, const std::string& help,
                       const std::string& default_text) {
  Spec s;
  s.name = name;
  s.metavar = metavar;
  s.help = help;
  s.default_text = default_text;
  specs_.push_back(s);
}

void OptionParser::flag(const std::string& name, const std::string& help) {
  Spec s;
  s.name = name;
  s.help = help;
  s.flag = true;
  specs_.push_back(s);
}

void OptionParser::section(const std::string& title) {
  Spec s;
  s.name = title;
  s.heading = true;
  specs_.push_back(s);
}

void OptionParser::positionals(const std::string& metavar, const std::string& help) {
  positional_metavar_ = metavar;
  positional_help_ = help;
}

const OptionParser::Spec* OptionParser::find(const std::string& name) const {
  for (const Spec& s : specs_)
    if (!s.heading && s.name == name) return &s;
  return nullptr;
}

// CLI11 parses (--name value, --name=value, flags, -h/--help, an option given twice); the values
// are read typed and range-checked by number(), integer(), choice() below, and every error is one
// UsageError line naming the option.
void OptionParser::parse(const std::vector<std::string>& args) {
  CLI::App app(summary_, program_ + " " + command_);
  app.set_help_flag();  // --help is ours (help()), not CLI11's text
  app.add_flag("-h,--help", help_);
  app.allow_extras(true);  // unknown options and positionals: ours, with a hint
  std::vector<std::string> stored(specs_.size());
  std::vector<CLI::Option*> options(specs_.size(), nullptr);
  for (size_t i = 0; i < specs_.size(); ++i) {
    const Spec& s = specs_[i];
    if (s.heading) continue;
    if (s.flag) {
      options[i] = app.add_flag("--" + s.name);
      options[i]->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    } else {
      options[i] = app.add_option("--" + s.name, stored[i]);
      options[i]->multi_option_policy(CLI::MultiOptionPolicy::Throw);
      options[i]->allow_extra_args(false);
    }
  }
  // A flag is given bare: CLI11 would read "--json=0" as a count.
  for (const std::string& a : args)
    for (const Spec& s : specs_)
      if (s.flag && a.rfind("--" + s.name + "=", 0) == 0)
        throw UsageError("--" + s.name + " takes no value");
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ArgumentMismatch& e) {
    for (size_t i = 0; i < specs_.size(); ++i) {
      if (!options[i]) continue;
      if (options[i]->count() > 1) throw UsageError("--" + specs_[i].name + " given twice");
      if (std::string(e.what()).rfind("--" + specs_[i].name + ":", 0) == 0)
        throw UsageError("--" + specs_[i].name + " needs a value (" + specs_[i].metavar + ")");
    }
    throw UsageError(e.what());
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  for (const std::string& extra : app.remaining()) {
    if (!positional_metavar_.empty() && (extra.empty() || extra[0] != '-')) {
      positional_values_.push_back(extra);
      continue;
    }
    if (extra.size() < 3 || extra.compare(0, 2, "--") != 0)
      throw UsageError("unexpected argument '" + extra + "' (options start with --; see --help)");
    const std::string name = extra.substr(2, extra.find('=') - 2);
    std::string hint;
    for (const Spec& s : specs_)
      if (!s.heading &&
          (s.name.find(name) != std::string::npos || name.find(s.name) != std::string::npos))
        hint = " (did you mean --" + s.name + "?)";
    throw UsageError("unknown option --" + name + hint);
  }
  for (size_t i = 0; i < specs_.size(); ++i) {
    if (!options[i] || options[i]->count() == 0) continue;
    values_.emplace_back(specs_[i].name, specs_[i].flag ? "" : stored[i]);
  }
}

std::string OptionParser::help() const {
  std::ostringstream out;
  out << "usage: " << program_ << " " << command_ << " [options]"
      << (positional_metavar_.empty() ? "" : " " + positional_metavar_) << "\n\n"
      << summary_ << "\n";
  if (!positional_metavar_.empty())
    out << "\n  " << positional_metavar_ << "  " << positional_help_ << "\n";
  size_t width = 0;
  for (const Spec& s : specs_)
    if (!s.heading) width = std::max(width, s.name.size() + (s.flag ? 0 : s.metavar.size() + 1));
  for (const Spec& s : specs_) {
    if (s.heading) {
      out << "\n" << s.name << ":\n";
      continue;
    }
    std::string left = "--" + s.name + (s.flag ? "" : " " + s.metavar);
    out << "  " << left << std::string(width + 4 - left.size(), ' ') << s.help;
    if (!s.default_text.empty()) out << " [" << s.default_text << "]";
    out << "\n";
  }
  out << "  --help" << std::string(width, ' ') << "this help\n";
  return out.str();
}

bool OptionParser::has(const std::string& name) const {
  for (const auto& kv : values_)
    if (kv.first == name) return true;
  return false;
}

std::string OptionParser::text(const std::string& name, const std::string& fallback) const {
  for (const auto& kv : values_)
    if (kv.first == name) return kv.second;
  return fallback;
}

double decimalInRange(const std::string& what, const std::string& t, double lo, double hi) {
  double x = 0.0;
  const NumberParse parsed = parseDecimal(t, &x);
  if (parsed == NumberParse::kMalformed)
    throw UsageError(what + ": expected a decimal number (like 6, -0.5 or 2.5e-3), got '" + t +
                     "'");
  if (parsed == NumberParse::kOutOfRange || x < lo || x > hi) {
    std::ostringstream m;
    m << what << ": " << t << " is out of range [" << lo << ", " << hi << "]";
    throw UsageError(m.str());
  }
  return x;
}

double OptionParser::number(const std::string& name, double fallback, double lo, double hi) const {
  if (!has(name)) return fallback;
  return decimalInRange("--" + name, text(name), lo, hi);
}

long OptionParser::integer(const std::string& name, long fallback, long lo, long hi) const {
  if (!has(name)) return fallback;
  const std::string t = text(name);
  long x = 0;
  const NumberParse parsed = parseDecimalInteger(t, &x);
  if (parsed == NumberParse::kMalformed)
    throw UsageError("--" + name + ": expected a decimal integer (like 50), got '" + t + "'");
  if (parsed == NumberParse::kOutOfRange || x < lo || x > hi)
    throw UsageError("--" + name + ": " + t + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return x;
}

std::vector<double> OptionParser::numbers(const std::string& name,
                                          const std::vector<double>& fallback,
                                          size_t max_count) const {
  if (!has(name)) return fallback;
  std::vector<double> out;
  const std::string t = text(name);
  std::stringstream in(t);
  std::string item;
  while (std::getline(in, item, ',')) {
    double x = 0.0;
    if (parseDecimal(item, &x) != NumberParse::kOk)
      throw UsageError("--" + name + ": expected comma-separated decimal numbers, got '" + t + "'");
    out.push_back(x);
  }
  if (!t.empty() && t.back() == ',')
    throw UsageError("--" + name + ": expected comma-separated decimal numbers, got '" + t + "'");
  if (out.empty()) throw UsageError("--" + name + ": expected at least one number");
  if (out.size() > max_count)
    throw UsageError("--" + name + ": " + std::to_string(out.size()) + " values, at most " +
                     std::to_string(max_count));
  return out;
}

std::string OptionParser::choice(const std::string& name, const std::string& fallback,
                                 const std::vector<std::string>& allowed) const {
  const std::string v = text(name, fallback);
  for (const std::string& a : allowed)
    if (a == v) return v;
  std::string list;
  for (size_t i = 0; i < allowed.size(); ++i)
    list += (i ? (i + 1 == allowed.size() ? " or " : ", ") : "") + allowed[i];
  throw UsageError("--" + name + ": expected " + list + ", got '" + v + "'");
}

}  // namespace analysis
}  // namespace walker_sim
