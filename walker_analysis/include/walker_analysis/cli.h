// Command-line parsing for walker_analysis: each subcommand declares its options (with help and
// defaults); values are read typed and range-checked, and every error names the option.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker_sim {
namespace analysis {
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Option values are decimal only: [+-]digits[.digits][e[+-]digits] for numbers ("1e3" and ".5"
// too), [+-]digits for integers. Hex ("0x10"), "nan", "inf", trailing characters ("1e3x"),
// white space and the empty string are kMalformed; a value beyond double's (or long's) range is
// kOutOfRange.
enum class NumberParse { kOk, kMalformed, kOutOfRange };
NumberParse parseDecimal(const std::string& text, double* value);
NumberParse parseDecimalInteger(const std::string& text, long* value);
// `text` as a decimal number in [lo, hi]; else UsageError "<what>: expected a decimal number
// (..), got '<text>'" or "<what>: <text> is out of range [lo, hi]".
double decimalInRange(const std::string& what, const std::string& text, double lo, double hi);

// The values one comma-separated option may hold (--values, --offsets-deg, the seeds).
constexpr size_t kMaxListValues = 1000;

class OptionParser {
 public:
  OptionParser(std::string program, std::string command, std::string summary);

  // A valued option ("--k 6"; "--k=6" works too). default_text is shown in --help only.
  void add(const std::string& name, const std::string& metavar, const std::string& help,
           const std::string& default_text = "");
  void flag(const std::string& name, const std::string& help);
  void section(const std::string& title);  // a heading in --help
  // Arguments that are not options are this command's (merge's files), else refused.
  void positionals(const std::string& metavar, const std::string& help);
  const std::vector<std::string>& positionalArgs() const { return positional_values_; }

  // Throws UsageError for unknown options, missing values and positional arguments.
  void parse(const std::vector<std::string>& args);

  bool helpRequested() const { return help_; }
  std::string help() const;

  bool has(const std::string& name) const;
  bool flagSet(const std::string& name) const { return has(name); }
  std::string text(const std::string& name, const std::string& fallback = "") const;
  // A number in [lo, hi]; fallback when absent. Throws UsageError naming the option otherwise.
  double number(const std::string& name, double fallback,
                double lo = -std::numeric_limits<double>::infinity(),
                double hi = std::numeric_limits<double>::infinity()) const;
  long integer(const std::string& name, long fallback, long lo, long hi) const;
  // Comma-separated numbers, at most max_count of them (each is a run of its own: a solve, a
  // seed); UsageError naming the option otherwise.
  std::vector<double> numbers(const std::string& name, const std::vector<double>& fallback,
                              size_t max_count = kMaxListValues) const;
  // One of the allowed words.
  std::string choice(const std::string& name, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;

 private:
  struct Spec {
    std::string name, metavar, help, default_text;
    bool flag = false;
    bool heading = false;
  };
  const Spec* find(const std::string& name) const;

  std::string program_, command_, summary_;
  std::vector<Spec> specs_;
  std::vector<std::pair<std::string, std::string>> values_;
  bool help_ = false;
  std::string positional_metavar_, positional_help_;
  std::vector<std::string> positional_values_;
};

}  // namespace analysis
}  // namespace walker_sim
