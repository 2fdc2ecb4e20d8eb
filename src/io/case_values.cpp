// The case file's scalars and mappings (io/case_schema.h): strict reading of one YAML node each,
// with messages "<key.path>: <what is wrong>, got <value>".
//
// Numbers are read by std::from_chars (decimal only, so `010` is ten, not octal eight), booleans
// are true/false, and null is never a value.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>

#include "io/case_schema.h"

namespace moldfill::io::schema {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw CaseError{path, message};
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

std::string num(double v) { return fmt::format("{}", v); }

std::string list_str(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// What a node holds, for "got ..." in messages.
std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "null (no value)";
    case YAML::NodeType::Scalar:
      return n.Scalar().empty() ? "''" : n.Scalar();
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

// ---- scalars --------------------------------------------------------------------------------

double to_double(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a number, got " + describe(n));
  const std::string& s = n.Scalar();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  double v = 0;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) fail(path, "number out of range, got " + s);
  if (b == e || ec != std::errc() || p != e) fail(path, "expected a number, got " + describe(n));
  if (!std::isfinite(v)) fail(path, "must be a finite number, got " + s);
  return v;
}

long long to_integer(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected an integer, got " + describe(n));
  const std::string& s = n.Scalar();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  long long v = 0;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) fail(path, "integer out of range, got " + s);
  if (b == e || ec != std::errc() || p != e) fail(path, "expected an integer, got " + describe(n));
  return v;
}

bool to_bool(const YAML::Node& n, const std::string& path) {
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(path, "expected true or false, got " + describe(n));
}

std::string to_string(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a string, got " + describe(n));
  return n.Scalar();
}

std::array<double, 2> to_vec2(const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 2)
    fail(path, "expected a list of two numbers [a, b], got " + describe(n));
  return {to_double(n[0], index(path, 0)), to_double(n[1], index(path, 1))};
}

int to_int_min(const YAML::Node& n, const std::string& path, int min, int max) {
  const long long v = to_integer(n, path);
  if (v < min || v > max) {
    fail(path, max == 1'000'000'000 ? fmt::format("must be an integer >= {}, got {}", min, v)
                                    : fmt::format("must be an integer in [{}, {}], got {}", min, max, v));
  }
  return static_cast<int>(v);
}

unsigned to_seed(const YAML::Node& n, const std::string& path) {
  const long long v = to_integer(n, path);
  if (v < 0 || v > std::numeric_limits<std::uint32_t>::max())
    fail(path, fmt::format("must be an integer in [0, 4294967295], got {}", v));
  return static_cast<unsigned>(v);
}

double positive(const YAML::Node& n, const std::string& path) {
  const double v = to_double(n, path);
  if (!(v > 0)) fail(path, "must be > 0, got " + num(v));
  return v;
}

double non_negative(const YAML::Node& n, const std::string& path) {
  const double v = to_double(n, path);
  if (!(v >= 0)) fail(path, "must be >= 0, got " + num(v));
  return v;
}

std::string vec(const std::array<double, 2>& v) { return fmt::format("[{}, {}]", num(v[0]), num(v[1])); }

// ---- mappings -------------------------------------------------------------------------------

namespace {

/// A key that is not a plain name (a list, a mapping, or nothing before the ':'), named as written
/// with its line and column: the key path of such a key would be empty or unreadable.
[[noreturn]] void fail_not_a_name(const std::string& path, const YAML::Node& key,
                                  const std::vector<std::string>& allowed) {
  const YAML::Mark mark = key.Mark();
  const std::string where =
      mark.line >= 0 ? fmt::format("at line {}, column {} ", mark.line + 1, mark.column + 1) : std::string();
  std::string what;
  if (key.IsNull()) {
    what = "the key " + where + "is empty (nothing before its ':')";
  } else {
    YAML::Emitter e;
    e << YAML::Flow << key;
    what = "the key " + std::string(e.c_str()) + " " + where + "is not a plain name";
  }
  fail(path.empty() ? "(top level)" : path,
       what + "; allowed " + (path.empty() ? std::string("top-level keys") : "keys of " + path) + ": " +
           list_str(allowed));
}

}  // namespace

Map::Map(const YAML::Node& node, std::string path, const std::vector<std::string>& allowed,
         const std::string& context)
    : node_(node), path_(std::move(path)) {
  if (!node_.IsMap()) {
    fail(path_.empty() ? "(top level)" : path_, "expected a mapping {key: value, ...}, got " +
                                                    describe(node_) +
                                                    (node_.IsNull() ? " (write {} for all defaults)" : ""));
  }
  std::map<std::string, int> seen;  // key -> its line (0-based; -1 where yaml-cpp has none)
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail_not_a_name(path_, kv.first, allowed);
    const std::string key = kv.first.Scalar();
    const int line = kv.first.Mark().line;
    if (const auto [it, fresh] = seen.emplace(key, line); !fresh)
      fail(join(path_, key), it->second < 0 || line < 0 ? std::string("duplicate key")
                             : it->second == line
                                 ? fmt::format("duplicate key (twice on line {})", line + 1)
                                 : fmt::format("duplicate key (lines {} and {})", it->second + 1, line + 1));
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      const std::string where = path_.empty() ? "top-level keys" : "keys of " + path_;
      fail(join(path_, key),
           (context.empty() ? "unknown key" : context) + "; allowed " + where + ": " + list_str(allowed));
    }
  }
}

YAML::Node Map::need(const std::string& key, const std::string& why) const {
  if (!has(key)) fail(join(path_, key), why);
  return node_[key];
}

}  // namespace moldfill::io::schema
