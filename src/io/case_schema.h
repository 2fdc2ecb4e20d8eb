// The case file's schema, shared by its pieces (io/case_values.cpp: scalars and mappings;
// io/case_sections.cpp: every section's keys; io/case_file.cpp: the public functions and --set).
// Not for use outside io/case_*.cpp.
//
// One source of truth: each section is a table of Key rows, and one row per key holds its name, how
// it is read and validated, and how the resolved case writes it. The same table gives the keys a
// mapping allows (and their order in "allowed keys ..." messages), the parse, the dump and the key
// paths the user set (Case::given_keys). Adding a key is one row (and its member in sim/Case.h).
// Enum spellings are one table each (Spelling), read by to_choice and written by spelling().
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "sim/Case.h"

namespace moldfill::io::schema {

// ---- errors and text ------------------------------------------------------------------------

/// An error at a key path; parse_case adds the source name (and the --set that caused it).
struct CaseError {
  std::string path, message;
};

[[noreturn]] void fail(const std::string& path, const std::string& message);

std::string join(const std::string& path, const std::string& key);
std::string index(const std::string& path, std::size_t i);
/// A number as messages and the dump write it (shortest round trip).
std::string num(double v);
std::string vec(const std::array<double, 2>& v);
std::string list_str(const std::vector<std::string>& v);
/// What a node holds, for "got ..." in messages.
std::string describe(const YAML::Node& n);

// ---- scalars --------------------------------------------------------------------------------

double to_double(const YAML::Node& n, const std::string& path);
long long to_integer(const YAML::Node& n, const std::string& path);
bool to_bool(const YAML::Node& n, const std::string& path);
std::string to_string(const YAML::Node& n, const std::string& path);
std::array<double, 2> to_vec2(const YAML::Node& n, const std::string& path);
int to_int_min(const YAML::Node& n, const std::string& path, int min, int max = 1'000'000'000);
unsigned to_seed(const YAML::Node& n, const std::string& path);
double positive(const YAML::Node& n, const std::string& path);
double non_negative(const YAML::Node& n, const std::string& path);

// ---- enums ----------------------------------------------------------------------------------

/// How a case file spells one value of an enum.
template <class E>
struct Spelling {
  const char* name;
  E value;
};

inline constexpr Spelling<sim::BcType> kBcTypes[] = {{"no_slip", sim::BcType::no_slip},
                                                     {"velocity", sim::BcType::velocity},
                                                     {"traction_free", sim::BcType::traction_free},
                                                     {"wetting", sim::BcType::wetting}};
inline constexpr Spelling<sim::DryWalls> kDryWalls[] = {{"traction_free", sim::DryWalls::traction_free},
                                                        {"free_slip", sim::DryWalls::free_slip}};
inline constexpr Spelling<sim::LinearSolverKind> kLinearSolvers[] = {
    {"auto", sim::LinearSolverKind::automatic},
    {"mumps", sim::LinearSolverKind::mumps},
    {"umfpack", sim::LinearSolverKind::umfpack}};
inline constexpr Spelling<bool> kReuse[] = {{"auto", true}, {"none", false}};           // solver.reuse
inline constexpr Spelling<bool> kEnergySolver[] = {{"auto", true}, {"direct", false}};  // solver.energy
inline constexpr Spelling<bool> kOnOverlap[] = {{"skip", false}, {"error", true}};  // injection.on_overlap
inline constexpr Spelling<sim::Motion> kMotions[] = {{"free", sim::Motion::free},
                                                     {"prescribed", sim::Motion::prescribed}};

/// The value spelled by n, or an error listing the spellings.
template <class E>
E to_choice(const YAML::Node& n, const std::string& path, std::span<const Spelling<E>> choices) {
  std::vector<std::string> names;
  for (const auto& c : choices) {
    if (n.IsScalar() && n.Scalar() == c.name) return c.value;
    names.push_back(c.name);
  }
  fail(path, "must be one of " + list_str(names) + ", got " + describe(n));
}
template <class E, std::size_t N>
E to_choice(const YAML::Node& n, const std::string& path, const Spelling<E> (&choices)[N]) {
  return to_choice(n, path, std::span<const Spelling<E>>(choices));
}

/// The spelling of v.
template <class E, std::size_t N>
std::string spelling(const Spelling<E> (&choices)[N], E v) {
  for (const auto& c : choices)
    if (c.value == v) return c.name;
  return "?";
}

// ---- mappings -------------------------------------------------------------------------------

/// A mapping whose keys are checked against an allowed list at construction.
class Map {
 public:
  Map(const YAML::Node& node, std::string path, const std::vector<std::string>& allowed,
      const std::string& context = "");
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node operator[](const std::string& key) const { return node_[key]; }
  /// The node of a required key.
  YAML::Node need(const std::string& key, const std::string& why = "required key is missing") const;
  std::string path(const std::string& key) const { return join(path_, key); }
  const std::string& path() const { return path_; }

 private:
  const YAML::Node node_;
  std::string path_;
};

// ---- key tables -----------------------------------------------------------------------------

/// The parse of one case: the case so far (later sections read earlier ones, e.g. particles.radius
/// against domain.height) and the key paths found in the file.
struct Context {
  sim::Case& c;
  std::set<std::string>& given;
};

/// One key of a mapping that is read into S.
template <class S>
struct Key {
  const char* name;
  /// Reads and validates the key's node (path: its key path) into s.
  void (*read)(Context& ctx, S& s, const YAML::Node& n, const std::string& path);
  /// The value as the resolved case writes it; "" leaves the key out (a default written as a comment).
  std::string (*write)(const S& s);
  bool required = false;
  /// Required only when this holds for the keys read before it (e.g. repulsion.range when enabled).
  bool (*needed)(const S& s) = nullptr;
  /// The message for a missing required key (default: the section's).
  const char* why = nullptr;
  /// Where write gives "" in a block mapping: the text of the comment line written instead.
  std::string (*comment)(const S& s) = nullptr;
};

template <class S>
std::vector<std::string> key_names(std::span<const Key<S>> keys) {
  std::vector<std::string> r;
  for (const auto& k : keys) r.push_back(k.name);
  return r;
}

/// Reads the keys of m (checked against the table already) in table order; a missing required key
/// fails with `missing`.
template <class S>
void read_keys(Context& ctx, const Map& m, S& s, std::span<const Key<S>> keys,
               const std::string& missing = "required key is missing") {
  // every required key that is missing, named in one message (a model changed by --set lacks all
  // of its parameters at once)
  std::vector<std::string> absent;
  for (const auto& k : keys)
    if (k.required && !m.has(k.name)) absent.emplace_back(k.name);
  for (const auto& k : keys) {
    if (!m.has(k.name)) {
      if (k.required || (k.needed && k.needed(s))) {
        std::string others;
        for (const auto& a : absent)
          if (a != k.name) others += (others.empty() ? "" : ", ") + a;
        m.need(k.name, std::string(k.why ? k.why : missing) +
                           (others.empty() ? "" : " (also missing: " + others + ")"));
      }
      continue;
    }
    ctx.given.insert(m.path(k.name));
    k.read(ctx, s, m[k.name], m.path(k.name));
  }
}

/// The mapping at node (path) with the keys of the table, read into s.
template <class S>
void read_mapping(Context& ctx, const YAML::Node& node, const std::string& path, S& s,
                  std::span<const Key<S>> keys, const std::string& context = "",
                  const std::string& missing = "required key is missing") {
  const Map m(node, path, key_names(keys), context);
  read_keys(ctx, m, s, keys, missing);
}

/// `{key: value, ...}` of the keys whose write is not "".
template <class S>
std::string flow(const S& s, std::span<const Key<S>> keys) {
  std::string out;
  for (const auto& k : keys) {
    const std::string v = k.write(s);
    if (!v.empty()) out += (out.empty() ? "" : ", ") + std::string(k.name) + ": " + v;
  }
  return "{" + out + "}";
}

/// One `indent key: value` line per key (or `indent# comment` where write gives ""); a value that
/// starts a new line (a block list) follows `key:` directly.
template <class S>
std::string block(const S& s, std::span<const Key<S>> keys, const std::string& indent) {
  std::string out;
  for (const auto& k : keys) {
    const std::string v = k.write(s);
    if (!v.empty())
      out += indent + k.name + (v.front() == '\n' ? ":" : ": ") + v + "\n";
    else if (k.comment)
      out += indent + "# " + k.comment(s) + "\n";
  }
  return out;
}

// ---- sections (io/case_boundaries.cpp, io/case_particles.cpp, io/case_sections.cpp) ---------------

void read_boundaries(Context& ctx, const YAML::Node& node);
/// Without a boundaries section: the filling problem's, or no-slip all round.
void default_boundaries(Context& ctx);
/// The boundaries block of the resolved case (commented out when implied or default).
std::string write_boundaries(const sim::Case& c);

void read_particles(Context& ctx, const YAML::Node& node);
/// The particles block of the resolved case ("# particles: none" without the section).
std::string write_particles(const sim::Case& c);

/// The thermal section (io/case_thermal.cpp) and a segment's thermal condition.
void read_thermal(Context& ctx, const YAML::Node& node);
std::string write_thermal(const sim::Case& c);
thermal::ThermalBc read_segment_thermal(Context& ctx, const YAML::Node& node, const std::string& path);
std::string write_segment_thermal(const thermal::ThermalBc& b);

/// The keys of fluid model `model` (empty for an unknown model).
std::vector<std::string> fluid_keys(const std::string& model);

/// The case from its YAML tree (after --set); default_name when it has no name.
sim::Case parse_tree(const YAML::Node& root, const std::string& default_name);
/// The resolved case (io::dump_case).
std::string dump(const sim::Case& c);

}  // namespace moldfill::io::schema
