// The case file (SPEC §5): YAML -> validated sim::Case, and back (dump_case).
//
// Parsing is strict: every mapping lists its allowed keys, anything else is an error naming the full
// key path; numbers are read by std::from_chars (decimal only, so `010` is ten, not octal eight),
// booleans are true/false, and null is never a value. Validation follows the key order of the file;
// the cross-section rules (ill-posed boundaries, intervals against dt, particles inside the domain)
// run after all sections are read.
#include "io/case_file.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "io/embedded_cases.h"

namespace moldfill::io {

namespace {

using sim::BcSegment;
using sim::BcType;
using sim::Case;
using sim::SideBc;

/// An error at a key path; parse_case adds the source name (and the --set that caused it).
struct CaseError {
  std::string path, message;
};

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

template <class E>
E to_choice(const YAML::Node& n, const std::string& path,
            const std::vector<std::pair<std::string, E>>& choices) {
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) {
    if (n.IsScalar() && n.Scalar() == name) return value;
    names.push_back(name);
  }
  fail(path, "must be one of " + list_str(names) + ", got " + describe(n));
}

std::array<double, 2> to_vec2(const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 2)
    fail(path, "expected a list of two numbers [a, b], got " + describe(n));
  return {to_double(n[0], index(path, 0)), to_double(n[1], index(path, 1))};
}

int to_int_min(const YAML::Node& n, const std::string& path, int min, int max = 1'000'000'000) {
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

// ---- mappings -------------------------------------------------------------------------------

/// A mapping whose keys are checked against an allowed list at construction.
class Map {
 public:
  Map(const YAML::Node& node, std::string path, const std::vector<std::string>& allowed,
      const std::string& context = "")
      : node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) {
      fail(path_.empty() ? "(top level)" : path_, "expected a mapping {key: value, ...}, got " +
                                                      describe(node_) +
                                                      (node_.IsNull() ? " (write {} for all defaults)" : ""));
    }
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) fail(path_, "keys must be plain names, got " + describe(kv.first));
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) fail(join(path_, key), "duplicate key");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        const std::string where = path_.empty() ? "top-level keys" : "keys of " + path_;
        fail(join(path_, key),
             (context.empty() ? "unknown key" : context) + "; allowed " + where + ": " + list_str(allowed));
      }
    }
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node operator[](const std::string& key) const { return node_[key]; }
  /// The node of a required key.
  YAML::Node need(const std::string& key, const std::string& why = "required key is missing") const {
    if (!has(key)) fail(join(path_, key), why);
    return node_[key];
  }
  std::string path(const std::string& key) const { return join(path_, key); }
  const std::string& path() const { return path_; }

 private:
  const YAML::Node node_;
  std::string path_;
};

// ---- sections -------------------------------------------------------------------------------

const std::vector<std::string> kTopKeys = {"name",      "domain",     "mesh",    "fluid",
                                           "air",       "body_force", "filling", "boundaries",
                                           "particles", "time",       "solver",  "output"};

const std::vector<std::pair<std::string, std::vector<std::string>>> kFluidModels = {
    {"newtonian", {"model", "viscosity"}},
    {"carreau-yasuda", {"model", "eta0", "eta_inf", "lambda", "n", "a"}},
    {"cross", {"model", "eta0", "eta_inf", "lambda", "n"}},
    {"power-law", {"model", "k", "n", "shear_rate_min"}},
};

const std::vector<std::pair<std::string, BcType>> kBcTypes = {{"no_slip", BcType::no_slip},
                                                              {"velocity", BcType::velocity},
                                                              {"traction_free", BcType::traction_free},
                                                              {"wetting", BcType::wetting}};

std::string bc_name(BcType t) {
  for (const auto& [name, type] : kBcTypes)
    if (type == t) return name;
  return "?";
}

bool valid_name(const std::string& s) {
  if (s.empty() || s[0] == '.' || s.size() > 200) return false;
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '-' || c == '_' || c == '.'; });
}

rheology::FluidModel parse_fluid(const YAML::Node& node) {
  if (!node.IsMap()) fail("fluid", "expected a mapping {model: ..., ...}, got " + describe(node));
  if (!node["model"])
    fail("fluid.model", "required key is missing; one of newtonian, carreau-yasuda, cross, power-law");
  std::vector<std::string> names;
  const std::vector<std::string>* keys = nullptr;
  const std::string model = node["model"].IsScalar() ? node["model"].Scalar() : "";
  for (const auto& [name, k] : kFluidModels) {
    names.push_back(name);
    if (name == model) keys = &k;
  }
  if (!keys) fail("fluid.model", "must be one of " + list_str(names) + ", got " + describe(node["model"]));
  const Map m(node, "fluid", *keys, "not a key of model " + model);
  auto need = [&](const std::string& key) { return m.need(key, "required for model " + model); };

  // η∞ ∈ [0, η0]: the viscosity falls from η0 to η∞ with the shear rate.
  auto eta_inf = [&](double eta0) {
    if (!m.has("eta_inf")) return 0.0;
    const double v = non_negative(m["eta_inf"], m.path("eta_inf"));
    if (v > eta0)
      fail(m.path("eta_inf"), fmt::format("must be in [0, eta0] = [0, {}], got {}", num(eta0), num(v)));
    return v;
  };
  // 0 < n <= 1: shear-thinning (n = 1 is the Newtonian limit). n > 1 (shear-thickening) makes η
  // grow without bound, outside the polymer melts this program is for and with no convergence
  // guarantee for the Picard loop; n <= 0 makes the shear stress decrease with the shear rate
  // (ill-posed for η∞ = 0).
  auto index_n = [&] {
    const double v = to_double(need("n"), m.path("n"));
    if (!(v > 0 && v <= 1)) fail(m.path("n"), "must be in (0, 1] (shear-thinning), got " + num(v));
    return v;
  };
  if (model == "newtonian") return rheology::Newtonian{positive(need("viscosity"), m.path("viscosity"))};
  if (model == "carreau-yasuda") {
    rheology::CarreauYasuda f;
    f.eta0 = positive(need("eta0"), m.path("eta0"));
    f.eta_inf = eta_inf(f.eta0);
    f.lambda = positive(need("lambda"), m.path("lambda"));
    f.n = index_n();
    f.a = positive(need("a"), m.path("a"));
    return f;
  }
  if (model == "cross") {
    rheology::Cross f;
    f.eta0 = positive(need("eta0"), m.path("eta0"));
    f.eta_inf = eta_inf(f.eta0);
    f.lambda = positive(need("lambda"), m.path("lambda"));
    f.n = index_n();
    return f;
  }
  rheology::PowerLaw f;
  f.k = positive(need("k"), m.path("k"));
  f.n = positive(need("n"), m.path("n"));
  if (m.has("shear_rate_min")) f.shear_rate_min = positive(m["shear_rate_min"], m.path("shear_rate_min"));
  return f;
}

/// One side: {type: ..., value: ...} or a list of segments [{to: a, type: ...}, {from: a, ...}].
SideBc parse_side(const YAML::Node& node, const std::string& path, double side_length) {
  const double tol = 1e-12 * side_length;
  auto segment_kind = [&](const Map& m, BcSegment& s) {
    s.type = to_choice(m.need("type"), m.path("type"), kBcTypes);
    if (s.type == BcType::velocity) {
      s.value = to_vec2(m.need("value", "required for type velocity: [ux, uy]"), m.path("value"));
    } else if (m.has("value")) {
      fail(m.path("value"), "only allowed with type velocity (this segment is " + bc_name(s.type) + ")");
    }
  };
  SideBc side;
  if (node.IsMap()) {
    const Map m(node, path, {"type", "value"},
                "not a key of a whole-side condition (segments with from/to are written as a list)");
    BcSegment s;
    s.from = 0;
    s.to = side_length;
    segment_kind(m, s);
    side.segments.push_back(s);
    return side;
  }
  if (!node.IsSequence())
    fail(path,
         "expected {type: ...} or a list of segments [{to: ..., type: ...}, ...], got " + describe(node));
  if (node.size() == 0) fail(path, "the list of segments is empty");
  const std::size_t n = node.size();
  std::vector<Map> maps;
  std::vector<std::optional<double>> from(n), to(n);
  for (std::size_t i = 0; i < n; ++i) {
    maps.emplace_back(node[i], index(path, i), std::vector<std::string>{"from", "to", "type", "value"});
    const Map& m = maps.back();
    if (m.has("from")) from[i] = to_double(m["from"], m.path("from"));
    if (m.has("to")) to[i] = to_double(m["to"], m.path("to"));
  }
  const std::string cover =
      fmt::format("segments must cover [0, {}] contiguously, in order", num(side_length));
  for (std::size_t i = 0; i < n; ++i) {
    const Map& m = maps[i];
    BcSegment s;
    if (i == 0) {
      if (from[i] && std::abs(*from[i]) > tol)
        fail(m.path("from"),
             fmt::format("the first segment must start at 0 ({}), got {}", cover, num(*from[i])));
      s.from = 0;
    } else {
      s.from = side.segments.back().to;
      if (from[i] && std::abs(*from[i] - s.from) > tol)
        fail(m.path("from"), fmt::format("must equal the previous segment's end {} ({}), got {}", num(s.from),
                                         cover, num(*from[i])));
    }
    if (i + 1 == n) {
      if (to[i] && std::abs(*to[i] - side_length) > tol)
        fail(m.path("to"), fmt::format("the last segment must end at the side's length {} ({}), got {}",
                                       num(side_length), cover, num(*to[i])));
      s.to = side_length;
    } else if (to[i]) {
      s.to = *to[i];
    } else if (from[i + 1]) {
      s.to = *from[i + 1];
    } else {
      fail(index(path, i), fmt::format("needs 'to' (or the next segment needs 'from'); {}", cover));
    }
    if (!(s.to > s.from + tol)) {
      fail(to[i] ? m.path("to") : index(path, i),
           fmt::format("segment [{}, {}] is empty or reversed ({}), got to = {}", num(s.from), num(s.to),
                       cover, num(s.to)));
    }
    if (s.to > side_length + tol)
      fail(m.path("to"), fmt::format("beyond the side's length {}, got {}", num(side_length), num(s.to)));
    segment_kind(m, s);
    side.segments.push_back(s);
  }
  return side;
}

SideBc whole_side(double length, BcType type, std::array<double, 2> value = {0, 0}) {
  BcSegment s;
  s.from = 0;
  s.to = length;
  s.type = type;
  s.value = value;
  return SideBc{{s}};
}

/// The boundaries of the filling problem (SPEC §1). The wall segments split at x = d; a node at
/// x = d belongs to the segment that starts there (the mold wall), as stokes::BcSegment says.
sim::Boundaries filling_boundaries(const Case& c) {
  const sim::Filling& f = *c.filling;
  const std::array<double, 2> U{f.inlet_velocity, 0};
  sim::Boundaries b;
  b.left = whole_side(c.height, BcType::velocity, U);
  b.right = whole_side(c.height, BcType::traction_free);
  BcSegment buffer{0, f.buffer_length, BcType::velocity, U};
  BcSegment mold{f.buffer_length, c.length, BcType::wetting, {0, 0}};
  b.bottom.segments = {buffer, mold};
  b.top.segments = {buffer, mold};
  b.given = false;
  return b;
}

/// Ill-posed cases (SPEC §1): rigid motions left free, or an enclosed flow with net boundary flux.
void check_well_posed(const Case& c) {
  const auto& b = c.boundaries;
  struct Side {
    const char* name;
    const SideBc* bc;
    std::array<double, 2> normal;
  };
  std::vector<Side> sides = {{"bottom", &b.bottom, {0, -1}}, {"top", &b.top, {0, 1}}};
  if (!c.periodic_x) {
    sides.push_back({"left", &b.left, {-1, 0}});
    sides.push_back({"right", &b.right, {1, 0}});
  }
  bool holds = false, open = false;
  double flux = 0, scale = 0;
  for (const auto& s : sides) {
    for (const auto& seg : s.bc->segments) {
      // without a filling section φ ≡ 1, so a wetting wall is always wetted: no-slip
      holds |= seg.type != BcType::traction_free;
      open |= seg.type == BcType::traction_free || (seg.type == BcType::wetting && c.filling);
      if (seg.type == BcType::velocity) {
        const double un = seg.value[0] * s.normal[0] + seg.value[1] * s.normal[1];
        flux += un * (seg.to - seg.from);
        scale += std::abs(un) * (seg.to - seg.from);
      }
    }
  }
  if (!holds) {
    if (c.periodic_x)
      fail("boundaries",
           "ill-posed with domain.periodic_x: neither bottom nor top has a no_slip, velocity or wetting "
           "segment, so "
           "a uniform translation of the fluid is left free");
    fail("boundaries",
         "ill-posed: no side has a no_slip, velocity or wetting segment, so rigid motions of the fluid are "
         "left free");
  }
  if (!open && std::abs(flux) > 1e-12 * scale) {
    fail("boundaries",
         fmt::format(
             "ill-posed: the flow is enclosed (no traction_free segment) but the boundary velocities have a "
             "net outflow (closed integral of u.n) of {}, not 0; an incompressible fluid needs zero net flux",
             num(flux)));
  }
}

/// `interval` must be a whole multiple of dt within 1e-9 relative (SPEC §2).
void check_multiple(const std::string& path, double interval, double dt) {
  const double k = std::round(interval / dt);
  if (k < 1 || std::abs(interval - k * dt) > 1e-9 * interval)
    fail(path, fmt::format("must be a whole multiple of time.dt = {}, got {} (= {} dt)", num(dt),
                           num(interval), num(interval / dt)));
}

/// Necessary condition for placing `count` centres at mutual distance >= 2R + gap in a w x h box:
/// discs of radius R + gap/2 in the box grown by that radius, at most the hexagonal packing density.
void check_packing(const std::string& path, int count, double R, double gap, double w, double h,
                   const std::string& zone) {
  if (w < 0 || h < 0)
    fail(path, fmt::format("{} cannot hold a particle of radius {} with min_gap {}", zone, num(R), num(gap)));
  const double r = R + gap / 2;
  const double capacity =
      std::numbers::pi / (2 * std::sqrt(3.0)) * (w + 2 * r) * (h + 2 * r) / (std::numbers::pi * r * r);
  if (count > capacity)
    fail(path,
         fmt::format("{} particles of radius {} with min_gap {} cannot fit in {} (at most about {} by the "
                     "densest packing), got {}",
                     count, num(R), num(gap), zone, static_cast<long long>(capacity), count));
}

void parse_particles(const YAML::Node& node, Case& c) {
  const Map m(node, "particles",
              {"radius", "collocation_points", "injection", "random", "repulsion", "list"});
  auto& p = c.particles;
  p.given = true;
  auto radius = [&](const YAML::Node& n, const std::string& path) {
    const double R = positive(n, path);
    if (!(2 * R < c.height))
      fail(path, fmt::format("must satisfy 2 R < domain.height = {}, got {}", num(c.height), num(R)));
    if (!(2 * R < c.length))
      fail(path, fmt::format("must satisfy 2 R < domain.length = {}, got {}", num(c.length), num(R)));
    return R;
  };
  if (m.has("radius")) p.radius = radius(m["radius"], m.path("radius"));
  if (m.has("collocation_points"))
    p.collocation_points = to_int_min(m["collocation_points"], m.path("collocation_points"), 3, 100000);
  const double R = p.radius;

  if (m.has("injection")) {
    const Map q(m["injection"], m.path("injection"),
                {"per_set", "interval", "until", "seed", "same_pattern", "min_gap", "on_overlap"});
    if (!c.filling) fail(q.path(), "needs a filling section (particles are injected into its buffer zone)");
    sim::Injection inj;
    inj.per_set = to_int_min(q.need("per_set"), q.path("per_set"), 1);
    inj.interval = positive(q.need("interval"), q.path("interval"));
    inj.until = q.has("until") ? non_negative(q["until"], q.path("until")) : c.time.end;
    if (q.has("seed")) inj.seed = to_seed(q["seed"], q.path("seed"));
    if (q.has("same_pattern")) inj.same_pattern = to_bool(q["same_pattern"], q.path("same_pattern"));
    if (q.has("min_gap")) inj.min_gap = non_negative(q["min_gap"], q.path("min_gap"));
    if (q.has("on_overlap"))
      inj.on_overlap_error =
          to_choice<bool>(q["on_overlap"], q.path("on_overlap"), {{"skip", false}, {"error", true}});
    // centres at least R + gap from the walls and x = 0, at least 2R + gap upstream of x = d (SPEC §2)
    const double g = inj.min_gap, d = c.filling->buffer_length;
    check_packing(q.path("per_set"), inj.per_set, R, g, (d - 2 * R - g) - (R + g), c.height - 2 * (R + g),
                  fmt::format("the buffer zone [0, {}] x [0, {}]", num(d), num(c.height)));
    p.injection = inj;
  }
  if (m.has("random")) {
    const Map q(m["random"], m.path("random"), {"count", "region", "seed", "min_gap"});
    sim::RandomPlacement r;
    r.count = to_int_min(q.need("count"), q.path("count"), 1);
    r.region = {0, c.length};
    if (q.has("region")) {
      r.region = to_vec2(q["region"], q.path("region"));
      if (!(r.region[0] >= 0 && r.region[0] < r.region[1] && r.region[1] <= c.length))
        fail(q.path("region"),
             fmt::format("must be [x0, x1] with 0 <= x0 < x1 <= domain.length = {}, got [{}, {}]",
                         num(c.length), num(r.region[0]), num(r.region[1])));
    }
    if (q.has("seed")) r.seed = to_seed(q["seed"], q.path("seed"));
    if (q.has("min_gap")) r.min_gap = non_negative(q["min_gap"], q.path("min_gap"));
    const double g = r.min_gap;
    const double x0 = c.periodic_x ? r.region[0] : std::max(r.region[0], R + g);
    const double x1 = c.periodic_x ? r.region[1] : std::min(r.region[1], c.length - R - g);
    check_packing(q.path("count"), r.count, R, g, x1 - x0, c.height - 2 * (R + g),
                  fmt::format("the region x in [{}, {}] (centres R + min_gap from the walls)",
                              num(r.region[0]), num(r.region[1])));
    p.random = r;
  }
  if (m.has("repulsion")) {
    const Map q(m["repulsion"], m.path("repulsion"), {"enabled", "range", "strength"});
    auto& rep = p.repulsion;
    if (q.has("enabled")) rep.enabled = to_bool(q["enabled"], q.path("enabled"));
    if (rep.enabled) {
      rep.range = positive(q.need("range", "required when repulsion is enabled (gap below which it acts)"),
                           q.path("range"));
      rep.strength = positive(q.need("strength", "required when repulsion is enabled (force scale)"),
                              q.path("strength"));
    } else {
      if (q.has("range")) rep.range = non_negative(q["range"], q.path("range"));
      if (q.has("strength")) rep.strength = non_negative(q["strength"], q.path("strength"));
    }
  }
  if (m.has("list")) {
    const YAML::Node list = m["list"];
    if (!list.IsSequence())
      fail(m.path("list"), "expected a list of particles [{x: ..., y: ...}, ...], got " + describe(list));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Map q(list[i], index(m.path("list"), i), {"x", "y", "radius", "motion", "velocity", "omega"});
      sim::ParticleSpec s;
      s.x = to_double(q.need("x"), q.path("x"));
      s.y = to_double(q.need("y"), q.path("y"));
      if (q.has("radius")) s.radius = radius(q["radius"], q.path("radius"));
      if (q.has("motion"))
        s.motion =
            to_choice<sim::Motion>(q["motion"], q.path("motion"),
                                   {{"free", sim::Motion::free}, {"prescribed", sim::Motion::prescribed}});
      for (const char* key : {"velocity", "omega"}) {
        if (q.has(key) && s.motion != sim::Motion::prescribed)
          fail(q.path(key), "only allowed with motion: prescribed (a free particle's motion is computed)");
      }
      if (q.has("velocity")) s.velocity = to_vec2(q["velocity"], q.path("velocity"));
      if (q.has("omega")) s.omega = to_double(q["omega"], q.path("omega"));
      const double r = s.radius.value_or(R);
      const bool inside_x = c.periodic_x ? (s.x >= 0 && s.x < c.length) : (s.x >= r && s.x <= c.length - r);
      if (!inside_x || !(s.y >= r && s.y <= c.height - r)) {
        fail(q.path(),
             fmt::format("particle at ({}, {}) with radius {} is not inside the domain clear of the walls: "
                         "needs {} and y in [{}, {}]",
                         num(s.x), num(s.y), num(r),
                         c.periodic_x ? fmt::format("x in [0, {})", num(c.length))
                                      : fmt::format("x in [{}, {}]", num(r), num(c.length - r)),
                         num(r), num(c.height - r)));
      }
      p.list.push_back(s);
    }
    for (std::size_t j = 0; j < p.list.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        const auto &a = p.list[i], &b = p.list[j];
        double dx = std::abs(a.x - b.x);
        if (c.periodic_x) dx = std::min(dx, c.length - dx);
        const double dist = std::hypot(dx, a.y - b.y), sum = a.radius.value_or(R) + b.radius.value_or(R);
        if (dist < sum)
          fail(index(m.path("list"), j),
               fmt::format("overlaps particles.list[{}]: centre distance {} < sum of radii {}", i, num(dist),
                           num(sum)));
      }
    }
  }
}

void parse_output(const YAML::Node& node, Case& c) {
  const Map m(node, "output", {"interval", "fields", "figures", "checkpoint_interval", "probes", "lines"});
  auto& o = c.output;
  if (m.has("interval")) o.interval = positive(m["interval"], m.path("interval"));
  if (m.has("fields")) o.fields = to_bool(m["fields"], m.path("fields"));
  if (m.has("figures")) o.figures = to_bool(m["figures"], m.path("figures"));
  if (m.has("checkpoint_interval"))
    o.checkpoint_interval = positive(m["checkpoint_interval"], m.path("checkpoint_interval"));
  auto point = [&](const YAML::Node& n, const std::string& path) {
    const auto p = to_vec2(n, path);
    if (!(p[0] >= 0 && p[0] <= c.length && p[1] >= 0 && p[1] <= c.height))
      fail(path, fmt::format("point ({}, {}) is outside the domain [0, {}] x [0, {}]", num(p[0]), num(p[1]),
                             num(c.length), num(c.height)));
    return p;
  };
  if (m.has("probes")) {
    const YAML::Node probes = m["probes"];
    if (!probes.IsSequence())
      fail(m.path("probes"), "expected a list of points [[x, y], ...], got " + describe(probes));
    for (std::size_t i = 0; i < probes.size(); ++i)
      o.probes.push_back(point(probes[i], index(m.path("probes"), i)));
  }
  if (m.has("lines")) {
    const YAML::Node lines = m["lines"];
    if (!lines.IsSequence())
      fail(m.path("lines"),
           "expected a list of lines [{from: [x, y], to: [x, y], n: N}, ...], got " + describe(lines));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const Map q(lines[i], index(m.path("lines"), i), {"from", "to", "n"});
      sim::LineProbe l;
      l.from = point(q.need("from"), q.path("from"));
      l.to = point(q.need("to"), q.path("to"));
      l.n = to_int_min(q.need("n"), q.path("n"), 2, 1000000);
      if (l.from == l.to) fail(q.path("to"), "must differ from 'from', got the same point");
      o.lines.push_back(l);
    }
  }
}

Case parse_tree(const YAML::Node& root, const std::string& default_name) {
  if (!root.IsDefined() || root.IsNull()) fail("(top level)", "the case file is empty");
  const Map m(root, "", kTopKeys);
  Case c;
  c.name = m.has("name") ? to_string(m["name"], "name") : default_name;
  if (!m.has("name") && !valid_name(c.name))
    fail("name",
         "required key is missing (the default, the file name '" + c.name + "', is not a valid name)");
  if (!valid_name(c.name))
    fail("name",
         "must be a non-empty name of letters, digits, '-', '_' and '.' (it names the output directory), "
         "got " +
             (c.name.empty() ? std::string("''") : c.name));

  const Map domain(m.need("domain"), "domain", {"length", "height", "periodic_x"});
  c.length = positive(domain.need("length"), domain.path("length"));
  c.height = positive(domain.need("height"), domain.path("height"));
  if (domain.has("periodic_x")) c.periodic_x = to_bool(domain["periodic_x"], domain.path("periodic_x"));

  const Map mesh(m.need("mesh"), "mesh", {"nx", "ny"});
  c.nx = to_int_min(mesh.need("nx"), mesh.path("nx"), 1);
  c.ny = to_int_min(mesh.need("ny"), mesh.path("ny"), 1);
  if (c.periodic_x && c.nx < 2)
    fail(mesh.path("nx"),
         fmt::format("must be >= 2 with domain.periodic_x (an element must not wrap onto itself), got {}",
                     c.nx));
  if (static_cast<long long>(c.nx) * c.ny > 100'000'000)
    fail("mesh", fmt::format("nx * ny must be <= 1e8, got {} x {}", c.nx, c.ny));

  c.fluid = parse_fluid(m.need("fluid"));
  if (m.has("air")) {
    const Map air(m["air"], "air", {"viscosity"});
    c.air_viscosity = positive(air.need("viscosity"), air.path("viscosity"));
  }
  if (m.has("body_force")) c.body_force = to_vec2(m["body_force"], "body_force");

  // time first: injection.until defaults to the end time
  if (m.has("time")) {
    const Map t(m["time"], "time", {"dt", "end"});
    if (t.has("dt")) c.time.dt = positive(t["dt"], t.path("dt"));
    if (t.has("end")) c.time.end = non_negative(t["end"], t.path("end"));
  }

  if (m.has("filling")) {
    const Map f(m["filling"], "filling",
                {"inlet_velocity", "buffer_length", "initial_fill_length", "dry_walls"});
    if (c.periodic_x)
      fail(
          "filling",
          "cannot be combined with domain.periodic_x: true (the filling problem has an inlet and an outlet)");
    sim::Filling fill;
    if (f.has("inlet_velocity"))
      fill.inlet_velocity = positive(f["inlet_velocity"], f.path("inlet_velocity"));
    if (f.has("buffer_length")) fill.buffer_length = to_double(f["buffer_length"], f.path("buffer_length"));
    if (!(fill.buffer_length > 0 && fill.buffer_length < c.length))
      fail(f.path("buffer_length"), fmt::format("must be in (0, domain.length) = (0, {}), got {}",
                                                num(c.length), num(fill.buffer_length)));
    if (f.has("initial_fill_length")) {
      const double l = to_double(f["initial_fill_length"], f.path("initial_fill_length"));
      if (!(l >= 0 && l <= c.length))
        fail(f.path("initial_fill_length"),
             fmt::format("must be in [0, domain.length] = [0, {}], got {}", num(c.length), num(l)));
      fill.initial_fill_length = l;
    }
    if (f.has("dry_walls"))
      fill.dry_walls = to_choice(
          f["dry_walls"], f.path("dry_walls"),
          std::vector<std::pair<std::string, sim::DryWalls>>{{"traction_free", sim::DryWalls::traction_free},
                                                             {"free_slip", sim::DryWalls::free_slip}});
    c.filling = fill;
  }

  if (m.has("boundaries")) {
    if (c.filling)
      fail("boundaries",
           "cannot be given together with filling: the filling section implies the boundaries (inlet "
           "velocity, buffer "
           "walls, wetting mold walls, traction-free outlet); remove one of the two");
    const Map b(m["boundaries"], "boundaries", {"bottom", "top", "left", "right"});
    auto side = [&](const char* key, double len) {
      return b.has(key) ? parse_side(b[key], b.path(key), len) : whole_side(len, BcType::no_slip);
    };
    c.boundaries.bottom = side("bottom", c.length);
    c.boundaries.top = side("top", c.length);
    c.boundaries.left = side("left", c.height);
    c.boundaries.right = side("right", c.height);
    c.boundaries.given = true;
  } else if (c.filling) {
    c.boundaries = filling_boundaries(c);
  } else {
    c.boundaries.bottom = whole_side(c.length, BcType::no_slip);
    c.boundaries.top = whole_side(c.length, BcType::no_slip);
    c.boundaries.left = whole_side(c.height, BcType::no_slip);
    c.boundaries.right = whole_side(c.height, BcType::no_slip);
    c.boundaries.given = false;
  }
  check_well_posed(c);

  if (m.has("particles")) parse_particles(m["particles"], c);

  if (m.has("solver")) {
    const Map s(m["solver"], "solver", {"linear", "picard_tol", "picard_max_iter", "reuse", "phi_limiter"});
    if (s.has("linear"))
      c.solver.linear = to_choice<sim::LinearSolverKind>(s["linear"], s.path("linear"),
                                                         {{"auto", sim::LinearSolverKind::automatic},
                                                          {"mumps", sim::LinearSolverKind::mumps},
                                                          {"umfpack", sim::LinearSolverKind::umfpack}});
    if (s.has("picard_tol")) c.solver.picard_tol = positive(s["picard_tol"], s.path("picard_tol"));
    if (s.has("picard_max_iter"))
      c.solver.picard_max_iter = to_int_min(s["picard_max_iter"], s.path("picard_max_iter"), 1);
    if (s.has("reuse"))
      c.solver.reuse = to_choice<bool>(s["reuse"], s.path("reuse"), {{"auto", true}, {"none", false}});
    if (s.has("phi_limiter")) c.solver.phi_limiter = to_bool(s["phi_limiter"], s.path("phi_limiter"));
  }

  if (m.has("output")) parse_output(m["output"], c);

  // intervals against dt (SPEC §2); a steady case (end 0) has no steps
  if (c.time.end > 0) {
    check_multiple("time.end", c.time.end, c.time.dt);
    if (c.output.interval) check_multiple("output.interval", *c.output.interval, c.time.dt);
    if (c.output.checkpoint_interval)
      check_multiple("output.checkpoint_interval", *c.output.checkpoint_interval, c.time.dt);
    if (c.particles.injection)
      check_multiple("particles.injection.interval", c.particles.injection->interval, c.time.dt);
  }
  return c;
}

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
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    fail("--set", "the value is not valid YAML: " + e.msg);
  }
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
  const std::string model = cf["model"].Scalar();
  for (const auto& [name, keys] : kFluidModels) {
    if (name != model) continue;
    std::vector<std::string> drop;
    for (const auto& kv : cf) {
      if (kv.first.IsScalar() && std::find(keys.begin(), keys.end(), kv.first.Scalar()) == keys.end())
        drop.push_back(kv.first.Scalar());
    }
    for (const auto& k : drop) fluid.remove(k);
  }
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

const embedded::File* find_builtin(const std::string& name) {
  for (const embedded::File* f = embedded::case_files; f->name; ++f)
    if (name == f->name) return f;
  return nullptr;
}

// ---- dump -----------------------------------------------------------------------------------

std::string vec(const std::array<double, 2>& v) { return fmt::format("[{}, {}]", num(v[0]), num(v[1])); }

std::string segment_yaml(const BcSegment& s, bool with_range) {
  std::string out = "{";
  if (with_range) out += fmt::format("from: {}, to: {}, ", num(s.from), num(s.to));
  out += "type: " + bc_name(s.type);
  if (s.type == BcType::velocity) out += ", value: " + vec(s.value);
  return out + "}";
}

std::string side_yaml(const SideBc& side, double length) {
  if (side.segments.size() == 1 && side.segments[0].from == 0 && side.segments[0].to == length)
    return segment_yaml(side.segments[0], false);
  std::string out = "[";
  for (std::size_t i = 0; i < side.segments.size(); ++i)
    out += (i ? ", " : "") + segment_yaml(side.segments[i], true);
  return out + "]";
}

std::string fluid_yaml(const rheology::FluidModel& f) {
  struct V {
    std::string operator()(const rheology::Newtonian& m) const {
      return fmt::format("{{model: newtonian, viscosity: {}}}", num(m.viscosity));
    }
    std::string operator()(const rheology::CarreauYasuda& m) const {
      return fmt::format("{{model: carreau-yasuda, eta0: {}, eta_inf: {}, lambda: {}, n: {}, a: {}}}",
                         num(m.eta0), num(m.eta_inf), num(m.lambda), num(m.n), num(m.a));
    }
    std::string operator()(const rheology::Cross& m) const {
      return fmt::format("{{model: cross, eta0: {}, eta_inf: {}, lambda: {}, n: {}}}", num(m.eta0),
                         num(m.eta_inf), num(m.lambda), num(m.n));
    }
    std::string operator()(const rheology::PowerLaw& m) const {
      return fmt::format("{{model: power-law, k: {}, n: {}, shear_rate_min: {}}}", num(m.k), num(m.n),
                         num(m.shear_rate_min));
    }
  };
  return std::visit(V{}, f);
}

}  // namespace

// ---- public ---------------------------------------------------------------------------------

sim::Case parse_case(const std::string& yaml_text, const std::string& source_name,
                     const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, std::string>> applied;  // (key path, the --set text)
  try {
    YAML::Node root;
    try {
      root = YAML::Load(yaml_text);
    } catch (const YAML::ParserException& e) {
      throw std::invalid_argument(fmt::format("{}: line {}, column {}: YAML syntax error: {}", source_name,
                                              e.mark.line + 1, e.mark.column + 1, e.msg));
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
    return parse_tree(root, stem(source_name));
  } catch (const CaseError& e) {
    std::string msg = source_name + ": " + e.path + ": " + e.message;
    for (auto it = applied.rbegin(); it != applied.rend(); ++it) {
      const std::string& k = it->first;
      const bool related = e.path == k || e.path.rfind(k + ".", 0) == 0 || e.path.rfind(k + "[", 0) == 0;
      if (related) {
        msg += " (from --set " + it->second + ")";
        break;
      }
    }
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
  std::ifstream in(case_arg, std::ios::binary);
  if (!in) {
    if (looks_like_path) throw std::invalid_argument("cannot open case file '" + case_arg + "'");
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

std::string dump_case(const sim::Case& c) {
  std::string y;
  auto line = [&](const std::string& s) { y += s + "\n"; };
  line("# resolved case: every key with its value (moldfill check)");
  std::string lower = c.name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return std::tolower(ch); });
  line("name: " + (lower == "null" ? "\"" + c.name + "\"" : c.name));
  line(fmt::format("domain: {{length: {}, height: {}, periodic_x: {}}}", num(c.length), num(c.height),
                   c.periodic_x));
  line(fmt::format("mesh: {{nx: {}, ny: {}}}", c.nx, c.ny));
  line("fluid: " + fluid_yaml(c.fluid));
  line(fmt::format("air: {{viscosity: {}}}", num(c.air_viscosity)));
  line("body_force: " + vec(c.body_force));
  if (c.filling) {
    const auto& f = *c.filling;
    line("filling:");
    line("  inlet_velocity: " + num(f.inlet_velocity));
    line("  buffer_length: " + num(f.buffer_length));
    if (f.initial_fill_length)
      line("  initial_fill_length: " + num(*f.initial_fill_length));
    else
      line("  # initial_fill_length: " + num(f.fill_length()) + "  (default: buffer_length)");
    line(std::string("  dry_walls: ") +
         (f.dry_walls == sim::DryWalls::free_slip ? "free_slip" : "traction_free"));
  } else {
    line("# filling: none (the whole domain is fluid)");
  }
  const auto& b = c.boundaries;
  const std::string pre = b.given ? "" : "#";
  line(b.given ? "boundaries:"
               : (c.filling ? "# boundaries: implied by filling (SPEC §1):"
                            : "# boundaries: default, all no_slip:"));
  line(pre + "  bottom: " + side_yaml(b.bottom, c.length));
  line(pre + "  top: " + side_yaml(b.top, c.length));
  line(pre + "  left: " + side_yaml(b.left, c.height) + (c.periodic_x ? "  # ignored: periodic_x" : ""));
  line(pre + "  right: " + side_yaml(b.right, c.height) + (c.periodic_x ? "  # ignored: periodic_x" : ""));
  if (c.particles.given) {
    const auto& p = c.particles;
    line("particles:");
    line("  radius: " + num(p.radius));
    if (p.collocation_points)
      line(fmt::format("  collocation_points: {}", *p.collocation_points));
    else
      line("  # collocation_points: default, ceil(8 R / h_e) (about one per element crossed)");
    if (p.injection) {
      const auto& q = *p.injection;
      line(fmt::format(
          "  injection: {{per_set: {}, interval: {}, until: {}, seed: {}, same_pattern: {}, min_gap: {}, "
          "on_overlap: {}}}",
          q.per_set, num(q.interval), num(q.until), q.seed, q.same_pattern, num(q.min_gap),
          q.on_overlap_error ? "error" : "skip"));
    }
    if (p.random) {
      const auto& r = *p.random;
      line(fmt::format("  random: {{count: {}, region: {}, seed: {}, min_gap: {}}}", r.count, vec(r.region),
                       r.seed, num(r.min_gap)));
    }
    line(fmt::format("  repulsion: {{enabled: {}, range: {}, strength: {}}}", p.repulsion.enabled,
                     num(p.repulsion.range), num(p.repulsion.strength)));
    if (p.list.empty()) {
      line("  list: []");
    } else {
      line("  list:");
      for (const auto& s : p.list) {
        std::string e = fmt::format("    - {{x: {}, y: {}", num(s.x), num(s.y));
        if (s.radius) e += ", radius: " + num(*s.radius);
        if (s.motion == sim::Motion::prescribed)
          e += fmt::format(", motion: prescribed, velocity: {}, omega: {}}}", vec(s.velocity), num(s.omega));
        else
          e += ", motion: free}";
        line(e);
      }
    }
  } else {
    line("# particles: none");
  }
  line(fmt::format("time: {{dt: {}, end: {}}}", num(c.time.dt), num(c.time.end)));
  const char* linear = c.solver.linear == sim::LinearSolverKind::mumps     ? "mumps"
                       : c.solver.linear == sim::LinearSolverKind::umfpack ? "umfpack"
                                                                           : "auto";
  line(fmt::format("solver: {{linear: {}, picard_tol: {}, picard_max_iter: {}, reuse: {}, phi_limiter: {}}}",
                   linear, num(c.solver.picard_tol), c.solver.picard_max_iter,
                   c.solver.reuse ? "auto" : "none", c.solver.phi_limiter));
  const auto& o = c.output;
  line("output:");
  if (o.interval)
    line("  interval: " + num(*o.interval));
  else
    line("  # interval: default, the end time (outputs at t = 0 and at the end)");
  line(fmt::format("  fields: {}", o.fields));
  line(fmt::format("  figures: {}", o.figures));
  if (o.checkpoint_interval)
    line("  checkpoint_interval: " + num(*o.checkpoint_interval));
  else
    line("  # checkpoint_interval: none (no checkpoints)");
  std::string probes;
  for (const auto& p : o.probes) probes += (probes.empty() ? "" : ", ") + vec(p);
  line("  probes: [" + probes + "]");
  if (o.lines.empty()) {
    line("  lines: []");
  } else {
    line("  lines:");
    for (const auto& l : o.lines)
      line(fmt::format("    - {{from: {}, to: {}, n: {}}}", vec(l.from), vec(l.to), l.n));
  }
  return y;
}

}  // namespace moldfill::io
