// The case file (docs/method.md): YAML -> validated sim::Case (the schema in io/case_schema.h and
// io/case_sections.cpp), the --set overrides applied to the tree before, and the built-in cases.
#include "io/case_file.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "io/case_schema.h"
#include "io/embedded_cases.h"

namespace moldfill::io {

namespace {

using schema::CaseError;
using schema::describe;
using schema::fail;
using schema::index;
using schema::join;
using schema::list_str;

// ---- overrides ------------------------------------------------------------------------------

struct Override {
  std::string key, display, value;
};

/// Splits "a.b[1].c" / "a.b.1.c" into components.
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < key.size(); ++i) {
    const char ch = key[i];
    if (ch == '.' || ch == '[' || ch == ']') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += ch;
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::optional<std::size_t> as_index(const std::string& s) {
  std::size_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

/// Applies `key=value` to the tree; returns the key path in the error-message form (a.b[1].c).
std::string apply_override(YAML::Node& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) fail("--set", "expected key.path=value");
  const std::string key = text.substr(0, eq), value_text = text.substr(eq + 1);
  const auto comps = split_key(key);
  if (comps.empty()) fail("--set", "expected key.path=value, the key is empty");
  // a forgotten value must not silently remove a key
  if (value_text.find_first_not_of(" \t") == std::string::npos)
    fail(key, fmt::format("--set needs a value after '='; write [] for an empty list, {{}} for an empty "
                          "mapping, or --set {}=null to remove the key (its default applies again)",
                          key));
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    fail("--set", "the value is not valid YAML: " + e.msg);
  }
  // a key twice inside the value: said here (the case's own check would give the value's lines as
  // if they were the file's)
  const std::function<void(const YAML::Node&, const std::string&)> no_twice = [&](const YAML::Node& n,
                                                                                  const std::string& at) {
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) no_twice(n[i], at + "[" + std::to_string(i) + "]");
    if (!n.IsMap()) return;
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (!k.empty() && !seen.insert(k).second)
        fail(key,
             fmt::format("the value holds the key '{}' twice{}", k, at.empty() ? "" : " (in " + at + ")"));
      no_twice(kv.second, at.empty() ? k : at + "." + k);
    }
  };
  no_twice(value, "");
  const bool remove = !value.IsDefined() || value.IsNull();
  if (!root.IsMap()) {
    if (root.IsDefined() && !root.IsNull()) fail("(top level)", "expected a mapping, got " + describe(root));
    root.reset(YAML::Node(YAML::NodeType::Map));
  }
  YAML::Node cur = root;
  std::string path;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::string& c = comps[i];
    const bool last = i + 1 == comps.size();
    if (cur.IsSequence()) {
      const auto k = as_index(c);
      if (!k || *k >= cur.size())
        fail(path, fmt::format("is a list of {} elements; '{}' is not an index of it", cur.size(), c));
      path = index(path, *k);
      if (last) {
        if (remove) fail(path, "list elements cannot be removed");
        cur[*k] = value;
        return path;
      }
      YAML::Node next = cur[*k];
      cur.reset(next);
      continue;
    }
    path = join(path, c);
    if (!cur.IsMap()) fail(path, "the parent of this key is not a mapping");
    const YAML::Node& ccur = cur;  // const lookup: no insertion
    const bool exists = static_cast<bool>(ccur[c]);
    if (last) {
      if (remove) {
        if (exists) cur.remove(c);
      } else {
        cur[c] = value;
      }
      return path;
    }
    if (!exists || ccur[c].IsNull()) cur[c] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[c];
    cur.reset(next);
  }
  return path;
}

/// Setting fluid.model by --set drops the fluid keys the new model does not have.
void prune_fluid(YAML::Node& root) {
  const YAML::Node& croot = root;
  if (!croot["fluid"]) return;
  YAML::Node fluid = root["fluid"];
  const YAML::Node& cf = fluid;
  if (!cf.IsMap() || !cf["model"] || !cf["model"].IsScalar()) return;
  const std::vector<std::string> keys = schema::fluid_keys(cf["model"].Scalar());
  if (keys.empty()) return;  // an unknown model: the parse names it
  std::vector<std::string> drop;
  for (const auto& kv : cf) {
    if (kv.first.IsScalar() && std::find(keys.begin(), keys.end(), kv.first.Scalar()) == keys.end())
      drop.push_back(kv.first.Scalar());
  }
  for (const auto& k : drop) fluid.remove(k);
}

std::string stem(const std::string& source) {
  std::string s =
      source.substr(source.find_last_of("/:") == std::string::npos ? 0 : source.find_last_of("/:") + 1);
  for (const std::string ext : {".yaml", ".yml"}) {
    if (s.size() > ext.size() && s.compare(s.size() - ext.size(), ext.size(), ext) == 0)
      return s.substr(0, s.size() - ext.size());
  }
  return s;
}

std::string description_of(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  const std::string tag = "# description:";
  while (std::getline(in, line)) {
    if (line.rfind(tag, 0) == 0) {
      std::string d = line.substr(tag.size());
      const auto b = d.find_first_not_of(" \t");
      const auto e = d.find_last_not_of(" \t\r");
      return b == std::string::npos ? "" : d.substr(b, e - b + 1);
    }
    if (!line.empty() && line[0] != '#') break;  // only the leading comment block
  }
  return "";
}

/// The start of each document, and nothing else, from yaml-cpp's event parser.
class DocumentStarts : public YAML::EventHandler {
 public:
  YAML::Mark last;
  void OnDocumentStart(const YAML::Mark& mark) override { last = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
  }
  void OnMapEnd() override {}
};

/// YAML::LoadAll with a guard: yaml-cpp 0.7 (Debian 12's) loops forever, allocating, on a ','
/// outside a [ ] or { } list (upstream issue 1040, fixed in 0.8): each pass of its document loop
/// yields an empty document at the same token. A first pass with the event parser stops where a
/// document would start at the place of the one before, with the syntax error yaml-cpp misses.
std::vector<YAML::Node> load_all_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  int previous = -1;
  for (int n = 0; parser.HandleNextDocument(starts); ++n) {
    if (n > 0 && starts.last.pos <= previous)
      throw YAML::ParserException(
          starts.last, starts.last.pos >= 0 && static_cast<std::size_t>(starts.last.pos) < text.size() &&
                               text[static_cast<std::size_t>(starts.last.pos)] == ','
                           ? "unexpected ',' (a list item separator outside a [ ] or { } list)"
                           : "unexpected token (no document can start here)");
    previous = starts.last.pos;
  }
  return YAML::LoadAll(text);
}

/// The line (1-based) where the second of several YAML documents starts: its '---' marker (a line
/// starting with "---" after the first document's content), else its first content line.
int second_document_line(const std::string& text, const std::vector<YAML::Node>& documents) {
  const int first_content = std::max(0, documents[0].Mark().line);  // 0-based; -1 for an empty one
  std::istringstream in(text);
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    const bool marker = line.rfind("---", 0) == 0 &&
                        (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    if (marker && k > first_content) return k + 1;
  }
  return documents[1].Mark().line >= 0 ? documents[1].Mark().line + 1 : 1;
}

/// A YAML syntax error at 0-based line `error_line` after a tab in the indentation of a line up to
/// it: said plainly (yaml-cpp reports what the tab broke, e.g. "illegal map value"), else "".
std::string indentation_hint(const std::string& text, int error_line) {
  std::istringstream in(text);
  std::string line;
  int nearest = -1;  // the last such line up to the error (blank and comment lines may hold tabs)
  for (int k = 0; std::getline(in, line) && k <= std::max(0, error_line); ++k) {
    const std::size_t lead = line.find_first_not_of(" \t");
    if (lead == std::string::npos || line[lead] == '#') continue;
    if (line.find('\t') < lead) nearest = k;
  }
  return nearest < 0
             ? ""
             : fmt::format(" (line {} indents with a tab: YAML indents with spaces only)", nearest + 1);
}

const embedded::File* find_builtin(const std::string& name) {
  for (const embedded::File* f = embedded::case_files; f->name; ++f)
    if (name == f->name) return f;
  return nullptr;
}

}  // namespace

// ---- public ---------------------------------------------------------------------------------

sim::Case parse_case(const std::string& yaml_text, const std::string& source_name,
                     const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, std::string>> applied;  // (key path, the --set text)
  try {
    YAML::Node root;
    try {
      const std::vector<YAML::Node> documents = load_all_documents(yaml_text);
      if (documents.size() > 1)
        throw std::invalid_argument(
            fmt::format("{}: line {}: a second YAML document starts here; a case file holds one document "
                        "(remove the '---' and what follows, or merge it into the first)",
                        source_name, second_document_line(yaml_text, documents)));
      if (!documents.empty()) root = documents.front();
    } catch (const YAML::ParserException& e) {
      throw std::invalid_argument(fmt::format("{}: line {}, column {}: YAML syntax error: {}{}", source_name,
                                              e.mark.line + 1, e.mark.column + 1, e.msg,
                                              indentation_hint(yaml_text, e.mark.line)));
    }
    if ((!root.IsDefined() || root.IsNull()) && overrides.empty())
      throw std::invalid_argument(
          source_name + ": the case file is empty (expected a mapping: name, domain, mesh, fluid, ...)");
    for (const auto& o : overrides) {
      std::string path;
      try {
        path = apply_override(root, o);
      } catch (CaseError& e) {
        e.message += " (from --set " + o + ")";
        throw;
      }
      applied.emplace_back(path, o);
      if (path == "fluid.model") prune_fluid(root);
    }
    return schema::parse_tree(root, stem(source_name));
  } catch (const CaseError& e) {
    std::string msg = source_name + ": " + (e.path.empty() ? "(top level)" : e.path) + ": " + e.message;
    // the newest --set of the key or a section holding it; else a --set fluid.model, whose
    // parameters' errors come from it
    auto source = std::find_if(applied.rbegin(), applied.rend(), [&](const auto& a) {
      const std::string& k = a.first;
      return e.path == k || e.path.rfind(k + ".", 0) == 0 || e.path.rfind(k + "[", 0) == 0;
    });
    if (source == applied.rend())
      source = std::find_if(applied.rbegin(), applied.rend(), [&](const auto& a) {
        return a.first == "fluid.model" && e.path.rfind("fluid.", 0) == 0;
      });
    if (source != applied.rend()) msg += " (from --set " + source->second + ")";
    throw std::invalid_argument(msg);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source_name + ": " + e.what());
  }
}

sim::Case load_case(const std::string& case_arg, const std::vector<std::string>& overrides) {
  auto ends_with = [&](const std::string& s) {
    return case_arg.size() >= s.size() && case_arg.compare(case_arg.size() - s.size(), s.size(), s) == 0;
  };
  const bool looks_like_path =
      case_arg.find('/') != std::string::npos || ends_with(".yaml") || ends_with(".yml");
  if (!looks_like_path) {
    if (const embedded::File* f = find_builtin(case_arg))
      return parse_case(reinterpret_cast<const char*>(f->text), "builtin:" + case_arg, overrides);
  }
  std::error_code ec;
  if (std::filesystem::is_directory(case_arg, ec))
    throw std::invalid_argument("'" + case_arg +
                                "' is a directory, not a case file: give a YAML file (e.g. " +
                                (std::filesystem::path(case_arg) / "case.yaml").string() +
                                ", the resolved case a run writes) or a built-in case name");
  std::ifstream in(case_arg, std::ios::binary);
  if (!in) {
    const int why = errno;
    if (looks_like_path) {
      // a built-in case's name with a file's ending (quick.yaml where no such file is): say so
      const std::string stem = std::filesystem::path(case_arg).stem().string();
      const bool builtin_stem =
          why == ENOENT && case_arg.find('/') == std::string::npos && find_builtin(stem) != nullptr;
      throw std::invalid_argument(
          "cannot open case file '" + case_arg + "': " + std::strerror(why) +
          (builtin_stem ? " (the built-in case is '" + stem + "', without .yaml)" : ""));
    }
    std::vector<std::string> names;
    for (const auto& b : builtin_cases()) names.push_back(b.name);
    throw std::invalid_argument("'" + case_arg + "' is neither a built-in case (" + list_str(names) +
                                ") nor a readable case file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_case(text.str(), case_arg, overrides);
}

std::vector<BuiltinCase> builtin_cases() {
  std::vector<BuiltinCase> out;
  for (const embedded::File* f = embedded::case_files; f->name; ++f)
    out.push_back({f->name, description_of(reinterpret_cast<const char*>(f->text))});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::string builtin_case_text(const std::string& name) {
  const embedded::File* f = find_builtin(name);
  if (!f) throw std::invalid_argument("no built-in case '" + name + "'");
  return reinterpret_cast<const char*>(f->text);
}

namespace {
void flatten(const YAML::Node& n, const std::string& key, std::map<std::string, std::string>& out) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      if (n.size() == 0) out[key] = "{}";
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        flatten(kv.second, key.empty() ? k : key + "." + k, out);
      }
      break;
    case YAML::NodeType::Sequence:
      if (n.size() == 0) out[key] = "[]";
      for (std::size_t i = 0; i < n.size(); ++i) flatten(n[i], key + "[" + std::to_string(i) + "]", out);
      break;
    case YAML::NodeType::Scalar:
      out[key] = n.Scalar();
      break;
    default:
      out[key] = "null";
  }
}
}  // namespace

std::map<std::string, std::string> flat_keys(const std::string& yaml_text) {
  std::map<std::string, std::string> out;
  flatten(YAML::Load(yaml_text), "", out);
  return out;
}

}  // namespace moldfill::io
