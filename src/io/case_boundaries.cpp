// The case file's boundaries section (io/case_schema.h): each side a whole-side condition or a list
// of segments covering it, the filling problem's implied boundaries, and the ill-posedness check.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "io/case_schema.h"

namespace moldfill::io::schema {

namespace {

using sim::BcSegment;
using sim::BcType;
using sim::Case;
using sim::SideBc;

SideBc whole_side(double length, BcType type, std::array<double, 2> value = {0, 0}) {
  BcSegment s;
  s.from = 0;
  s.to = length;
  s.type = type;
  s.value = value;
  return SideBc{{s}};
}

/// The boundaries of the filling problem (docs/method.md). The wall segments split at x = d; a node
/// at x = d belongs to the segment that starts there (the mold wall), as stokes::BcSegment says.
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

sim::Boundaries no_slip_boundaries(const Case& c) {
  sim::Boundaries b;
  b.bottom = whole_side(c.length, BcType::no_slip);
  b.top = whole_side(c.length, BcType::no_slip);
  b.left = whole_side(c.height, BcType::no_slip);
  b.right = whole_side(c.height, BcType::no_slip);
  b.given = false;
  return b;
}

/// A segment: `{type: ..., value: ...}` (value with type velocity only) with from/to in a list.
const Key<BcSegment> kSegmentKeys[] = {
    {.name = "from",  // read with the list (contiguity), written in a list only
     .read = [](Context&, BcSegment&, const YAML::Node&, const std::string&) {},
     .write = [](const BcSegment&) { return std::string(); }},
    {.name = "to",
     .read = [](Context&, BcSegment&, const YAML::Node&, const std::string&) {},
     .write = [](const BcSegment&) { return std::string(); }},
    {.name = "type",
     .read = [](Context&, BcSegment& s, const YAML::Node& n,
                const std::string& p) { s.type = to_choice(n, p, kBcTypes); },
     .write = [](const BcSegment& s) { return spelling(kBcTypes, s.type); },
     .required = true},
    {.name = "value",
     .read =
         [](Context&, BcSegment& s, const YAML::Node& n, const std::string& p) {
           if (s.type != BcType::velocity)
             fail(p, "only allowed with type velocity (this segment is " + spelling(kBcTypes, s.type) + ")");
           s.value = to_vec2(n, p);
         },
     .write = [](const BcSegment& s) { return s.type == BcType::velocity ? vec(s.value) : ""; },
     .needed = [](const BcSegment& s) { return s.type == BcType::velocity; },
     .why = "required for type velocity: [ux, uy]"},
    {.name = "thermal",
     .read = [](Context& ctx, BcSegment& s, const YAML::Node& n,
                const std::string& p) { s.thermal = read_segment_thermal(ctx, n, p); },
     .write =
         [](const BcSegment& s) {
           return s.thermal.type == thermal::ThermalBcType::insulated ? std::string()
                                                                      : write_segment_thermal(s.thermal);
         }},
};

/// One side: {type: ..., value: ...} or a list of segments [{to: a, type: ...}, {from: a, ...}].
SideBc read_side(Context& ctx, const YAML::Node& node, const std::string& path, double side_length) {
  const double tol = 1e-12 * side_length;
  const std::span<const Key<BcSegment>> whole(kSegmentKeys + 2, 3);  // without from and to
  SideBc side;
  if (node.IsMap()) {
    const Map m(node, path, key_names(whole),
                "not a key of a whole-side condition (segments with from/to are written as a list)");
    BcSegment s;
    s.from = 0;
    s.to = side_length;
    read_keys(ctx, m, s, whole);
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
    maps.emplace_back(node[i], index(path, i), key_names<BcSegment>(kSegmentKeys));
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
    read_keys(ctx, m, s, whole);
    side.segments.push_back(s);
  }
  return side;
}

std::string write_side(const SideBc& side, double length) {
  const std::span<const Key<BcSegment>> whole(kSegmentKeys + 2, 3);
  if (side.segments.size() == 1 && side.segments[0].from == 0 && side.segments[0].to == length)
    return flow(side.segments[0], whole);
  std::string out = "[";
  for (std::size_t i = 0; i < side.segments.size(); ++i) {
    const auto& s = side.segments[i];
    const std::string f = flow(s, whole);
    out += (i ? ", " : "") + fmt::format("{{from: {}, to: {}, ", num(s.from), num(s.to)) + f.substr(1);
  }
  return out + "]";
}

/// The sides; the side's length is the domain's length (bottom, top) or height (left, right).
template <SideBc sim::Boundaries::*side, bool across>
Key<Case> side_key(const char* name) {
  return {
      .name = name,
      .read =
          [](Context& ctx, Case& c, const YAML::Node& n, const std::string& p) {
            c.boundaries.*side = read_side(ctx, n, p, across ? c.height : c.length);
          },
      .write = [](const Case& c) { return write_side(c.boundaries.*side, across ? c.height : c.length); }};
}
const Key<Case> kBoundaryKeys[] = {
    side_key<&sim::Boundaries::bottom, false>("bottom"), side_key<&sim::Boundaries::top, false>("top"),
    side_key<&sim::Boundaries::left, true>("left"), side_key<&sim::Boundaries::right, true>("right")};

/// Ill-posed cases (docs/method.md): rigid motions left free, or an enclosed flow with net boundary flux.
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

}  // namespace

void read_boundaries(Context& ctx, const YAML::Node& node) {
  Case& c = ctx.c;
  if (c.filling)
    fail("boundaries",
         "cannot be given together with filling: the filling section implies the boundaries (inlet "
         "velocity, buffer walls, wetting mold walls, traction-free outlet); remove one of the two");
  const Map m(node, "boundaries", key_names<Case>(kBoundaryKeys));
  c.boundaries = no_slip_boundaries(c);
  read_keys<Case>(ctx, m, c, kBoundaryKeys);
  c.boundaries.given = true;
  check_well_posed(c);
}

void default_boundaries(Context& ctx) {
  ctx.c.boundaries = ctx.c.filling ? filling_boundaries(ctx.c) : no_slip_boundaries(ctx.c);
  check_well_posed(ctx.c);
}

std::string write_boundaries(const Case& c) {
  const auto& b = c.boundaries;
  const std::string pre = b.given ? "" : "#";
  std::string y = b.given ? "boundaries:\n"
                          : (c.filling ? "# boundaries: implied by filling (docs/method.md §1):\n"
                                       : "# boundaries: default, all no_slip:\n");
  for (const auto& k : kBoundaryKeys) {
    const bool across = std::string(k.name) == "left" || std::string(k.name) == "right";
    y += pre + "  " + k.name + ": " + k.write(c) + (across && c.periodic_x ? "  # ignored: periodic_x" : "") +
         "\n";
  }
  return y;
}

}  // namespace moldfill::io::schema
