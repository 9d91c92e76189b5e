#include "walker_ros_utils/message_bounds.h"

#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

namespace walker_ros_utils {
namespace {

constexpr int kMaxNesting = 64;

struct Primitive {
  const char* name;
  std::uint32_t bytes;
};
// ROS's built-in types (string apart); byte and char are the old names of int8 and uint8.
constexpr Primitive kPrimitives[] = {
    {"bool", 1},   {"int8", 1},    {"uint8", 1},   {"byte", 1},   {"char", 1},
    {"int16", 2},  {"uint16", 2},  {"int32", 4},   {"uint32", 4}, {"int64", 8},
    {"uint64", 8}, {"float32", 4}, {"float64", 8}, {"time", 8},   {"duration", 8},
};

const Primitive* primitive(const std::string& name) {
  for (const Primitive& p : kPrimitives)
    if (name == p.name) return &p;
  return nullptr;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return std::string();
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

bool isSeparator(const std::string& line) {
  return line.size() >= 3 && line.find_first_not_of('=') == std::string::npos;
}

std::string packageOf(const std::string& datatype) {
  const auto slash = datatype.find('/');
  return slash == std::string::npos ? std::string() : datatype.substr(0, slash);
}

struct RawField {
  std::string type;  // without the brackets
  std::string name;
  bool array = false;
  bool fixed_array = false;
  std::uint64_t length = 0;
  int line = 0;
};

struct Section {
  std::string name;
  std::vector<RawField> fields;
};

[[noreturn]] void fail(const std::string& section, int line, const std::string& what) {
  std::ostringstream s;
  s << "message definition of " << section << ", line " << line << ": " << what;
  throw std::invalid_argument(s.str());
}

RawField parseField(const std::string& section, int line_number, const std::string& line) {
  std::istringstream words(line);
  std::string type, name, extra;
  words >> type >> name;
  if (type.empty() || name.empty() || (words >> extra))
    fail(section, line_number, "'" + line + "' is not 'type name'");
  RawField f;
  f.name = name;
  f.line = line_number;
  const auto bracket = type.find('[');
  if (bracket == std::string::npos) {
    f.type = type;
    return f;
  }
  if (type.back() != ']') fail(section, line_number, "'" + type + "' is not a type");
  f.type = type.substr(0, bracket);
  f.array = true;
  const std::string length = type.substr(bracket + 1, type.size() - bracket - 2);
  if (!length.empty()) {
    if (length.size() > 9 || length.find_first_not_of("0123456789") != std::string::npos)
      fail(section, line_number, "'" + type + "' has no valid array length");
    f.fixed_array = true;
    f.length = std::stoull(length);
  }
  if (f.type.empty()) fail(section, line_number, "'" + type + "' is not a type");
  return f;
}

std::vector<Section> splitSections(const std::string& datatype, const std::string& definition) {
  std::vector<Section> sections(1);
  sections[0].name = datatype;
  std::istringstream in(definition);
  std::string raw;
  int line_number = 0;
  bool expect_name = false;
  while (std::getline(in, raw)) {
    ++line_number;
    const std::string line = trim(raw);
    if (isSeparator(line)) {
      expect_name = true;
      continue;
    }
    if (expect_name) {
      if (line.empty()) continue;
      if (line.compare(0, 4, "MSG:") != 0)
        fail(datatype, line_number, "a section after '===' does not start with 'MSG: pkg/Type'");
      sections.push_back(Section{trim(line.substr(4)), {}});
      expect_name = false;
      continue;
    }
    // A constant ("type NAME=value", whose value may hold '#') or a comment: not a field.
    const auto hash = line.find('#');
    const auto equals = line.find('=');
    if (equals != std::string::npos && (hash == std::string::npos || equals < hash)) continue;
    const std::string field = trim(line.substr(0, hash));
    if (field.empty()) continue;
    sections.back().fields.push_back(parseField(sections.back().name, line_number, field));
  }
  return sections;
}

std::string resolveType(const std::string& type, const std::string& section) {
  if (type == "Header") return "std_msgs/Header";
  if (type.find('/') != std::string::npos) return type;
  return packageOf(section) + "/" + type;
}

std::uint64_t multiplyCapped(std::uint64_t a, std::uint64_t b) {
  std::uint64_t product;
  if (__builtin_mul_overflow(a, b, &product)) return UINT64_MAX;
  return product;
}

std::uint64_t addCapped(std::uint64_t a, std::uint64_t b) {
  std::uint64_t sum;
  if (__builtin_add_overflow(a, b, &sum)) return UINT64_MAX;
  return sum;
}

}  // namespace

struct MessageSchema::Cursor {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t position;
  std::uint64_t left() const { return size - position; }
  std::uint32_t readCount() {
    std::uint32_t n;
    std::memcpy(&n, data + position, 4);  // little-endian, as the machines ROS runs on
    position += 4;
    return n;
  }
};

MessageSchema MessageSchema::parse(const std::string& datatype, const std::string& definition) {
  const std::vector<Section> sections = splitSections(datatype, definition);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    if (i > 0 && index.count(sections[i].name))
      fail(datatype, 0, "the type " + sections[i].name + " is defined twice");
    index[sections[i].name] = i;
  }
  MessageSchema schema;
  schema.datatype_ = datatype;
  schema.types_.resize(sections.size());
  for (std::size_t i = 0; i < sections.size(); ++i) {
    Type& t = schema.types_[i];
    t.name = sections[i].name;
    for (const RawField& raw : sections[i].fields) {
      Field f;
      f.name = raw.name;
      f.type_name = raw.type;
      f.arity =
          !raw.array ? Arity::kOne : (raw.fixed_array ? Arity::kFixedArray : Arity::kVariableArray);
      f.array_length = raw.length;
      if (const Primitive* p = primitive(raw.type)) {
        f.kind = Kind::kFixed;
        f.fixed_bytes = p->bytes;
      } else if (raw.type == "string") {
        f.kind = Kind::kString;
      } else {
        const std::string full = resolveType(raw.type, t.name);
        const auto found = index.find(full);
        if (found == index.end())
          fail(t.name, raw.line, "the type " + full + " is not defined in the text");
        f.kind = Kind::kMessage;
        f.message = found->second;
        f.type_name = full;
      }
      t.fields.push_back(f);
    }
  }
  // Sizes, depth first; a type met again while its own size is being computed is a cycle.
  enum class Mark { kNone, kBusy, kDone };
  std::vector<Mark> marks(schema.types_.size(), Mark::kNone);
  std::vector<std::size_t> stack{0};
  // Iterative post-order so that a hostile, deeply nested definition cannot exhaust the stack.
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    Type& t = schema.types_[i];
    if (marks[i] == Mark::kNone) {
      marks[i] = Mark::kBusy;
      for (const Field& f : t.fields) {
        if (f.kind != Kind::kMessage) continue;
        if (marks[f.message] == Mark::kBusy)
          fail(t.name, 0, "the type " + schema.types_[f.message].name + " contains itself");
        if (marks[f.message] == Mark::kNone) stack.push_back(f.message);
      }
      if (stack.size() > (1u << 20)) fail(datatype, 0, "types nested too deeply");
      continue;
    }
    stack.pop_back();
    if (marks[i] == Mark::kDone) continue;
    bool fixed = true;
    std::uint64_t bytes = 0;
    for (const Field& f : t.fields) {
      std::uint64_t one = 0;
      bool one_fixed = true;
      if (f.kind == Kind::kFixed) {
        one = f.fixed_bytes;
      } else if (f.kind == Kind::kString) {
        one = 4;
        one_fixed = false;
      } else {
        one = schema.types_[f.message].size_bytes;
        one_fixed = schema.types_[f.message].fixed_size;
      }
      switch (f.arity) {
        case Arity::kOne:
          bytes = addCapped(bytes, one);
          fixed = fixed && one_fixed;
          break;
        case Arity::kFixedArray:
          bytes = addCapped(bytes, multiplyCapped(one, f.array_length));
          fixed = fixed && one_fixed;
          break;
        case Arity::kVariableArray:
          bytes = addCapped(bytes, 4);
          fixed = false;
          break;
      }
    }
    t.fixed_size = fixed;
    t.size_bytes = bytes;
    marks[i] = Mark::kDone;
  }
  return schema;
}

std::uint64_t MessageSchema::minimumBytes() const {
  return types_.empty() ? 0 : types_[0].size_bytes;
}

std::uint64_t MessageSchema::elementMinimumBytes(const Field& f) const {
  if (f.kind == Kind::kFixed) return f.fixed_bytes;
  if (f.kind == Kind::kString) return 4;
  return types_[f.message].size_bytes;
}

std::string MessageSchema::check(const std::uint8_t* data, std::size_t size,
                                 const MessageLimits& limits) const {
  if (size > limits.max_message_bytes) {
    std::ostringstream s;
    s << size << " bytes: more than the " << limits.max_message_bytes << " bytes allowed for a "
      << datatype_;
    return s.str();
  }
  Cursor cursor{data, size, 0};
  std::string why = checkType(0, &cursor, limits, "", 0);
  if (!why.empty()) return why;
  if (cursor.position != size) {
    std::ostringstream s;
    s << size - cursor.position << " bytes left over after a whole " << datatype_ << " of "
      << cursor.position << " bytes";
    return s.str();
  }
  return std::string();
}

std::string MessageSchema::checkType(std::size_t type, Cursor* cursor, const MessageLimits& limits,
                                     const std::string& path, int depth) const {
  const Type& t = types_[type];
  if (t.fixed_size) {
    if (t.size_bytes > cursor->left()) {
      std::ostringstream s;
      s << (path.empty() ? t.name : path) << ": " << t.size_bytes << " bytes needed, "
        << cursor->left() << " left";
      return s.str();
    }
    cursor->position += t.size_bytes;
    return std::string();
  }
  if (depth > kMaxNesting) return path + ": nested more than 64 deep";
  for (const Field& f : t.fields) {
    std::string why =
        checkField(f, cursor, limits, path.empty() ? f.name : path + "." + f.name, depth);
    if (!why.empty()) return why;
  }
  return std::string();
}

std::string MessageSchema::checkField(const Field& f, Cursor* cursor, const MessageLimits& limits,
                                      const std::string& path, int depth) const {
  if (f.arity == Arity::kOne) return checkOne(f, cursor, limits, path, depth);
  std::uint64_t count = f.array_length;
  if (f.arity == Arity::kVariableArray) {
    if (cursor->left() < 4) {
      std::ostringstream s;
      s << path << ": no room for its element count (" << cursor->left() << " bytes left)";
      return s.str();
    }
    count = cursor->readCount();
    if (count > limits.max_array_elements) {
      std::ostringstream s;
      s << path << ": " << count << " " << f.type_name << " elements declared, more than the "
        << limits.max_array_elements << " allowed";
      return s.str();
    }
  }
  const std::uint64_t element = elementMinimumBytes(f);
  const std::uint64_t needed = multiplyCapped(count, element);
  if (needed > cursor->left()) {
    std::ostringstream s;
    s << path << ": " << count << " " << f.type_name << " elements declared (at least " << needed
      << " bytes), " << cursor->left() << " bytes left";
    return s.str();
  }
  const bool fixed_elements =
      f.kind == Kind::kFixed || (f.kind == Kind::kMessage && types_[f.message].fixed_size);
  if (fixed_elements) {
    cursor->position += needed;
    return std::string();
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    std::string why = checkOne(f, cursor, limits, path + "[" + std::to_string(i) + "]", depth);
    if (!why.empty()) return why;
  }
  return std::string();
}

std::string MessageSchema::checkOne(const Field& f, Cursor* cursor, const MessageLimits& limits,
                                    const std::string& path, int depth) const {
  switch (f.kind) {
    case Kind::kFixed:
      if (f.fixed_bytes > cursor->left()) {
        std::ostringstream s;
        s << path << ": a " << f.type_name << " needs " << f.fixed_bytes << " bytes, "
          << cursor->left() << " left";
        return s.str();
      }
      cursor->position += f.fixed_bytes;
      return std::string();
    case Kind::kString: {
      if (cursor->left() < 4) {
        std::ostringstream s;
        s << path << ": no room for a string's length (" << cursor->left() << " bytes left)";
        return s.str();
      }
      const std::uint64_t length = cursor->readCount();
      if (length > limits.max_string_bytes || length > cursor->left()) {
        std::ostringstream s;
        s << path << ": a string of " << length << " bytes declared, ";
        if (length > limits.max_string_bytes)
          s << "more than the " << limits.max_string_bytes << " allowed";
        else
          s << cursor->left() << " bytes left";
        return s.str();
      }
      cursor->position += length;
      return std::string();
    }
    case Kind::kMessage:
      return checkType(f.message, cursor, limits, path, depth + 1);
  }
  return std::string();
}

}  // namespace walker_ros_utils
