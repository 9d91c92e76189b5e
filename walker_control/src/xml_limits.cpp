#include "walker_control/xml_limits.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <utility>
#include <vector>

namespace walker_control {
namespace {
std::string hexByte(unsigned char c) {
  char buffer[8];
  std::snprintf(buffer, sizeof(buffer), "0x%02x", static_cast<unsigned>(c));
  return buffer;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool isAsciiAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isHexDigit(char c) { return isDigit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
// TinyXML's name characters: ASCII letters, '_' and every byte >= 0x80 start a name; digits,
// '-', '.' and ':' may follow.
bool isNameStart(char c) {
  return isAsciiAlpha(c) || c == '_' || static_cast<unsigned char>(c) >= 0x80;
}
bool isNameChar(char c) { return isNameStart(c) || isDigit(c) || c == '-' || c == '.' || c == ':'; }

// The first pass: text, not binary. No NUL (TinyXML would stop there), no control characters but
// tab, newline and carriage return, valid UTF-8, and no U+FEFF (but a leading byte-order mark),
// U+FFFE or U+FFFF, which TinyXML skips as white space where it skips white space.
std::string checkText(const std::string& s) {
  size_t line = 1;
  const size_t n = s.size();
  const size_t start = (n >= 3 && s.compare(0, 3, "\xEF\xBB\xBF") == 0) ? 3 : 0;
  for (size_t i = start; i < n;) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == 0) return "a NUL byte at offset " + std::to_string(i) + ": not a text file";
    if (c < 0x80) {
      if (c == '\n') ++line;
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        return "a control character " + hexByte(c) + " at line " + std::to_string(line) +
               ": not a text file";
      ++i;
      continue;
    }
    size_t length = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;  // no surrogates
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    }
    bool valid = length > 0 && i + length <= n;
    for (size_t k = 1; valid && k < length; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      valid = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xbf);
    }
    if (!valid)
      return "not UTF-8 text (byte " + hexByte(c) + " at line " + std::to_string(line) + ")";
    if (c == 0xef && (s.compare(i, 3, "\xEF\xBB\xBF") == 0 ||
                      s.compare(i, 3, "\xEF\xBF\xBE") == 0 || s.compare(i, 3, "\xEF\xBF\xBF") == 0))
      return "a byte-order mark or noncharacter (U+FEFF, U+FFFE, U+FFFF) at line " +
             std::to_string(line) + ": not allowed after the start";
    i += length;
  }
  return "";
}

// An attribute of a start tag as the scan reads it: the raw value (entities not decoded) and where
// the value starts in the text.
struct XmlAttribute {
  std::string name, value;
  size_t at = 0;
};

// Told of every element the scan enters and leaves (depth 1: the root). start() returns "" to go
// on, or why the text is refused and the offset to report it at.
class ElementVisitor {
 public:
  virtual ~ElementVisitor() = default;
  virtual std::string start(int depth, const std::string& name,
                            const std::vector<XmlAttribute>& attributes, size_t* at) = 0;
  virtual void end(int depth) = 0;
};

// The second pass: the structure, as TinyXML 2.6 will read it (tinyxmlparser.cpp: Identify,
// TiXmlElement::Parse and ReadValue, TiXmlAttribute::Parse, TiXmlComment, TiXmlText for CDATA,
// TiXmlUnknown, TiXmlDeclaration, GetEntity). Whatever TinyXML would read differently from this
// scan, or read past the end of the text, is refused here as not well-formed.
class Scanner {
 public:
  Scanner(const std::string& s, const XmlLimits& limits, ElementVisitor* visitor = nullptr)
      : s_(s), n_(s.size()), limits_(limits), visitor_(visitor) {}

  std::string run() {
    size_t i = (n_ >= 3 && s_.compare(0, 3, "\xEF\xBB\xBF") == 0) ? 3 : 0;
    bool element_seen = false;
    while (i < n_) {
      const char c = s_[i];
      if (c != '<') {
        if (depth_ == 0) {
          if (!isSpace(c)) return fail(i, "text outside the root element");
          ++i;
        } else if (c == '&') {
          const size_t end = entityEnd(i);
          if (end == 0) return fail(i, "'&' that starts no entity (&name; &#N; or &#xH;)");
          i = end;
        } else {
          ++i;
        }
        continue;
      }
      if (startsWith(i, "<?")) {
        i = processingInstruction(i);
      } else if (startsWith(i, "<!--")) {
        const size_t end = s_.find("-->", i + 4);
        if (end == std::string::npos) return fail(i, "comment not closed (no -->)");
        i = end + 3;
      } else if (startsWith(i, "<![CDATA[")) {
        if (depth_ == 0) return fail(i, "CDATA outside the root element");
        const size_t end = s_.find("]]>", i + 9);
        if (end == std::string::npos) return fail(i, "CDATA section not closed (no ]]>)");
        i = end + 3;
      } else if (startsWith(i, "<!")) {  // <!DOCTYPE ...>: TinyXML skips it to the first '>'
        const size_t end = s_.find('>', i + 2);
        if (end == std::string::npos) return fail(i, "'<!' not closed (no >)");
        i = end + 1;
      } else if (startsWith(i, "</")) {
        i = endTag(i);
      } else if (i + 1 < n_ && isNameStart(s_[i + 1])) {
        element_seen = true;
        i = startTag(i);
      } else {
        return fail(i, "'<' that starts no tag");
      }
      if (!error_.empty()) return finish();
    }
    if (depth_ > 0) {
      const std::string name = open_.empty() ? std::string() : std::string(open_.back());
      return fail(n_, "element <" + name + "> not closed");
    }
    if (!element_seen) return fail(n_, "no element");
    return finish();
  }

 private:
  bool startsWith(size_t i, const char* prefix) const {
    return s_.compare(i, std::strlen(prefix), prefix) == 0;
  }

  // The position after a strict entity at s_[i] == '&', or 0. TinyXML's GetEntity takes "&#"
  // up to the next ';' anywhere, so only these three forms may reach it.
  size_t entityEnd(size_t i) const {
    size_t j = i + 1;
    if (j < n_ && s_[j] == '#') {
      ++j;
      const bool hex = j < n_ && s_[j] == 'x';
      if (hex) ++j;
      const size_t digits = j;
      while (j < n_ && (hex ? isHexDigit(s_[j]) : isDigit(s_[j]))) ++j;
      if (j == digits) return 0;
    } else {
      if (!(j < n_ && (isAsciiAlpha(s_[j]) || s_[j] == '_' || s_[j] == ':'))) return 0;
      while (j < n_ && (isAsciiAlpha(s_[j]) || isDigit(s_[j]) || s_[j] == '_' || s_[j] == ':' ||
                        s_[j] == '.' || s_[j] == '-'))
        ++j;
    }
    if (!(j < n_ && s_[j] == ';')) return 0;
    return j + 1;
  }

  // <?xml ...?> (TinyXML's declaration, which reads quoted values) or any other <?...?>
  // (TinyXML's "unknown": up to the first '>'). Accepted: quoted strings without white space,
  // quotes, '<', '>' or '&' inside, and no '<', '>' or '&' outside them, so that both end at the
  // same '>'.
  size_t processingInstruction(size_t i) {
    size_t j = i + 2;
    while (j < n_) {
      const char c = s_[j];
      if (c == '>') {
        if (j < i + 3 || s_[j - 1] != '?') {
          fail(i, "processing instruction must end with ?>");
          return n_;
        }
        return j + 1;
      }
      if (c == '<' || c == '&') {
        fail(j, std::string("'") + c + "' inside a <?...?> processing instruction");
        return n_;
      }
      if (c == '"' || c == '\'') {
        size_t k = j + 1;
        while (k < n_ && s_[k] != c) {
          const char v = s_[k];
          if (isSpace(v) || v == '"' || v == '\'' || v == '<' || v == '>' || v == '&') {
            fail(k, "a quoted value in <?...?> must be one word (no spaces, quotes, <, > or &)");
            return n_;
          }
          ++k;
        }
        if (k >= n_) break;
        j = k + 1;
        continue;
      }
      ++j;
    }
    fail(i, "processing instruction not closed (no ?>)");
    return n_;
  }

  size_t name(size_t i) const {
    if (!(i < n_ && isNameStart(s_[i]))) return i;
    while (i < n_ && isNameChar(s_[i])) ++i;
    return i;
  }

  size_t skipSpace(size_t i) const {
    while (i < n_ && isSpace(s_[i])) ++i;
    return i;
  }

  size_t startTag(size_t i) {
    const size_t name_begin = i + 1;
    const size_t name_end = name(name_begin);
    size_t j = name_end;
    attributes_.clear();
    while (true) {
      j = skipSpace(j);
      if (j >= n_) {
        fail(i, "start tag <" + s_.substr(name_begin, name_end - name_begin) + " not closed");
        return n_;
      }
      if (s_[j] == '/') {
        if (!(j + 1 < n_ && s_[j + 1] == '>')) {
          fail(j, "'/' not followed by '>' in a tag");
          return n_;
        }
        enter(i, name_begin, name_end);
        leave();
        return j + 2;
      }
      if (s_[j] == '>') {
        enter(i, name_begin, name_end);
        return j + 1;
      }
      const size_t attribute_begin = j;
      // An attribute: name = "value" or 'value'.
      const size_t attribute_end = name(j);
      if (attribute_end == j) {
        fail(j, "an attribute name expected");
        return n_;
      }
      j = skipSpace(attribute_end);
      if (!(j < n_ && s_[j] == '=')) {
        fail(j, "'=' expected after the attribute name");
        return n_;
      }
      j = skipSpace(j + 1);
      if (!(j < n_ && (s_[j] == '"' || s_[j] == '\''))) {
        fail(j, "attribute value must be quoted");
        return n_;
      }
      const char quote = s_[j];
      ++j;
      const size_t value_begin = j;
      while (j < n_ && s_[j] != quote) {
        if (s_[j] == '<') {
          fail(j, "'<' inside an attribute value");
          return n_;
        }
        if (s_[j] == '&') {
          const size_t end = entityEnd(j);
          if (end == 0) {
            fail(j, "'&' that starts no entity (&name; &#N; or &#xH;)");
            return n_;
          }
          j = end;
        } else {
          ++j;
        }
      }
      if (j >= n_) {
        fail(n_, "attribute value not closed");
        return n_;
      }
      if (visitor_)
        attributes_.push_back({s_.substr(attribute_begin, attribute_end - attribute_begin),
                               s_.substr(value_begin, j - value_begin), value_begin});
      ++j;
    }
  }

  size_t endTag(size_t i) {
    const size_t name_begin = i + 2;
    const size_t name_end = name(name_begin);
    const size_t j = skipSpace(name_end);
    if (name_end == name_begin || !(j < n_ && s_[j] == '>')) {
      fail(i, "malformed end tag");
      return n_;
    }
    if (depth_ == 0) {
      fail(i,
           "end tag </" + s_.substr(name_begin, name_end - name_begin) + "> without a start tag");
      return n_;
    }
    if (depth_ <= limits_.max_depth) {
      const std::string closing = s_.substr(name_begin, name_end - name_begin);
      if (closing != open_.back()) {
        fail(i, "</" + closing + "> closes <" + std::string(open_.back()) + ">");
        return n_;
      }
    }
    leave();
    return j + 1;
  }

  void enter(size_t at, size_t name_begin, size_t name_end) {
    ++depth_;
    if (depth_ <= limits_.max_depth) open_.push_back(s_.substr(name_begin, name_end - name_begin));
    if (depth_ > max_depth_) {
      max_depth_ = depth_;
      if (depth_ == limits_.max_depth + 1) deepest_at_ = at;
    }
    if (visitor_ && refused_.empty()) {
      size_t where = at;
      refused_ = visitor_->start(depth_, s_.substr(name_begin, name_end - name_begin), attributes_,
                                 &where);
      if (!refused_.empty())
        refused_ += " (line " + std::to_string(lineAndColumn(where).first) + ")";
    }
  }

  void leave() {
    if (visitor_) visitor_->end(depth_);
    if (depth_ <= limits_.max_depth) open_.pop_back();
    --depth_;
  }

  std::pair<size_t, size_t> lineAndColumn(size_t at) const {
    size_t line = 1, column = 1;
    for (size_t k = 0; k < at && k < n_; ++k) {
      if (s_[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return {line, column};
  }

  std::string fail(size_t at, const std::string& what) {
    if (error_.empty()) {
      const auto lc = lineAndColumn(at);
      error_ = "not well-formed XML at line " + std::to_string(lc.first) + ", column " +
               std::to_string(lc.second) + ": " + what;
    }
    return finish();
  }

  // The depth limit broken anywhere wins over a syntax error, and a syntax error over what the
  // visitor refuses: each is what the caller must fix first.
  std::string finish() const {
    if (max_depth_ > limits_.max_depth)
      return "XML nested " + std::to_string(max_depth_) + " deep (at most " +
             std::to_string(limits_.max_depth) + " allowed; level " +
             std::to_string(limits_.max_depth + 1) + " at line " +
             std::to_string(lineAndColumn(deepest_at_).first) + ")";
    return error_.empty() ? refused_ : error_;
  }

  const std::string& s_;
  const size_t n_;
  const XmlLimits limits_;
  int depth_ = 0;
  int max_depth_ = 0;
  size_t deepest_at_ = 0;
  std::vector<std::string> open_;  // the names of the open elements, at most max_depth
  std::string error_;
  ElementVisitor* visitor_;
  std::vector<XmlAttribute> attributes_;  // of the start tag being read (with a visitor)
  std::string refused_;                   // the visitor's first refusal
};

// The attributes urdfdom reads as numbers (urdf_parser's link.cpp, joint.cpp, pose.cpp).
bool isNumericAttribute(const std::string& element, const std::string& attribute) {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> numeric = {
      {"origin", {"xyz", "rpy"}},
      {"mass", {"value"}},
      {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
      {"axis", {"xyz"}},
      {"limit", {"lower", "upper", "effort", "velocity"}},
      {"dynamics", {"damping", "friction"}},
      {"safety_controller", {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"}},
      {"calibration", {"rising", "falling", "reference_position"}},
      {"mimic", {"multiplier", "offset"}},
      {"box", {"size"}},
      {"cylinder", {"radius", "length"}},
      {"capsule", {"radius", "length"}},
      {"sphere", {"radius"}},
      {"mesh", {"scale"}},
      {"color", {"rgba"}},
  };
  for (const auto& [name, attributes] : numeric)
    if (name == element)
      for (const std::string& a : attributes)
        if (a == attribute) return true;
  return false;
}

// [+-]digits[.digits][e[+-]digits] (".5" and "5." too): what a URDF's numbers are written as.
bool isDecimal(const std::string& t) {
  size_t i = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
  size_t digits = 0;
  while (i < t.size() && isDigit(t[i])) ++i, ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && isDigit(t[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    const size_t exponent = i;
    while (i < t.size() && isDigit(t[i])) ++i;
    if (i == exponent) return false;
  }
  return i == t.size();
}

// A value as a message shows it: at most 40 characters.
std::string clipped(const std::string& value) {
  return value.size() > 40 ? value.substr(0, 40) + "..." : value;
}

// "" when `token` is a decimal number a double holds (*value), else why not.
std::string numberProblem(const std::string& token, double* value) {
  if (!isDecimal(token)) return "'" + clipped(token) + "' is not a decimal number";
  errno = 0;
  *value = std::strtod(token.c_str(), nullptr);
  if (std::isinf(*value))
    return clipped(token) + " is beyond the range of a double (at most 1.8e308 in magnitude)";
  if (errno == ERANGE)
    return clipped(token) + " is too small for a double (at least 2.2e-308 in magnitude, or 0)";
  return "";
}

// The numbers of a URDF's links, joints and materials (the root's children of those names).
class UrdfNumbers : public ElementVisitor {
 public:
  std::string start(int depth, const std::string& name, const std::vector<XmlAttribute>& attributes,
                    size_t* at) override {
    if (depth == 2 && (name == "link" || name == "joint" || name == "material")) {
      std::string label = name + " ''";
      for (const XmlAttribute& a : attributes)
        if (a.name == "name") label = name + " '" + clipped(a.value) + "'";
      owners_.emplace_back(depth, label);
    }
    if (owners_.empty()) return "";
    for (const XmlAttribute& a : attributes) {
      if (!isNumericAttribute(name, a.name)) continue;
      const std::string where =
          owners_.back().second + ": <" + name + " " + a.name + "=\"" + clipped(a.value) + "\">: ";
      *at = a.at;
      std::istringstream tokens(a.value);
      std::string token;
      bool any = false;
      while (tokens >> token) {
        any = true;
        double v = 0.0;
        const std::string problem = numberProblem(token, &v);
        if (!problem.empty()) return where + problem;
        if (a.name == "rpy" && !(std::abs(v) <= kUrdfMaxAngle_rad)) {
          std::ostringstream out;
          out << where << clipped(token) << " rad is out of range: allowed [" << -kUrdfMaxAngle_rad
              << ", " << kUrdfMaxAngle_rad << "] rad (one turn either way)";
          return out.str();
        }
      }
      if (!any) return where + "no number";
    }
    return "";
  }

  void end(int depth) override {
    if (!owners_.empty() && owners_.back().first == depth) owners_.pop_back();
  }

 private:
  std::vector<std::pair<int, std::string>> owners_;  // (depth, "link 'name'")
};

std::string checkXml(const std::string& text, const XmlLimits& limits, ElementVisitor* visitor) {
  if (text.size() > limits.max_bytes)
    return std::to_string(text.size()) + " bytes (at most " + std::to_string(limits.max_bytes) +
           " allowed)";
  const std::string not_text = checkText(text);
  if (!not_text.empty()) return not_text;
  return Scanner(text, limits, visitor).run();
}
}  // namespace

std::string checkXmlText(const std::string& text, const XmlLimits& limits) {
  return checkXml(text, limits, nullptr);
}

std::string checkUrdfText(const std::string& text, const XmlLimits& limits) {
  UrdfNumbers numbers;
  return checkXml(text, limits, &numbers);
}

std::string readTextFile(const std::string& path, std::size_t max_bytes, std::string* text) {
  text->clear();
  auto kind = [](mode_t mode) -> std::string {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
  };
  const std::string too_large = "larger than " + std::to_string(max_bytes) + " bytes (at most " +
                                std::to_string(max_bytes) + " allowed)";
  // stat first, so that a device or FIFO is never opened (opening one can block or act).
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "not a regular file (" + kind(st.st_mode) + ")";
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) return too_large;
  // O_NONBLOCK: should the path have become a FIFO since, open() does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return std::strerror(errno);
  std::string why;
  if (::fstat(fd, &st) != 0)
    why = std::strerror(errno);
  else if (!S_ISREG(st.st_mode))
    why = "not a regular file (" + kind(st.st_mode) + ")";
  std::string buffer;
  if (why.empty()) {
    buffer.resize(max_bytes + 1);
    size_t got = 0;
    while (got < buffer.size()) {
      const ssize_t r = ::read(fd, &buffer[got], buffer.size() - got);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) {
        why = std::strerror(errno);
        break;
      }
      if (r == 0) break;
      got += static_cast<size_t>(r);
    }
    if (why.empty() && got > max_bytes) why = too_large;
    buffer.resize(got);
  }
  ::close(fd);
  if (!why.empty()) return why;
  *text = std::move(buffer);
  return "";
}

}  // namespace walker_control
