// The case file's particles section (io/case_schema.h): radius, collocation points, injection into
// the buffer zone, random placement, repulsion and the listed particles, each key one row.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "io/case_schema.h"
#include "mesh/Grid.h"
#include "particles/ParticleSet.h"
#include "particles/geometry.h"
#include "particles/retraction.h"

namespace moldfill::io::schema {

namespace {

using sim::Case;

/// A particle radius: 2R below the domain's height and length.
double radius(const Case& c, const YAML::Node& n, const std::string& path) {
  const double R = positive(n, path);
  if (!(2 * R < c.height))
    fail(path, fmt::format("must satisfy 2 R < domain.height = {}, got {}", num(c.height), num(R)));
  if (!(2 * R < c.length))
    fail(path, fmt::format("must satisfy 2 R < domain.length = {}, got {}", num(c.length), num(R)));
  return R;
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

std::string yes_no(bool b) { return b ? "true" : "false"; }

// ---- injection ------------------------------------------------------------------------------

using sim::Injection;
const Key<Injection> kInjectionKeys[] = {
    {.name = "per_set",
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.per_set = to_int_min(n, p, 1); },
     .write = [](const Injection& q) { return std::to_string(q.per_set); },
     .required = true},
    {.name = "interval",
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.interval = positive(n, p); },
     .write = [](const Injection& q) { return num(q.interval); },
     .required = true},
    {.name = "until",  // default: time.end (set before the keys are read)
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.until = non_negative(n, p); },
     .write = [](const Injection& q) { return num(q.until); }},
    {.name = "seed",
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.seed = to_seed(n, p); },
     .write = [](const Injection& q) { return std::to_string(q.seed); }},
    {.name = "same_pattern",
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.same_pattern = to_bool(n, p); },
     .write = [](const Injection& q) { return yes_no(q.same_pattern); }},
    {.name = "min_gap",
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.min_gap = non_negative(n, p); },
     .write = [](const Injection& q) { return num(q.min_gap); }},
    {.name = "on_overlap",
     .read = [](Context&, Injection& q, const YAML::Node& n,
                const std::string& p) { q.on_overlap_error = to_choice(n, p, kOnOverlap); },
     .write = [](const Injection& q) { return spelling(kOnOverlap, q.on_overlap_error); }},
};

void read_injection(Context& ctx, Case& c, const YAML::Node& node, const std::string& path) {
  const Map q(node, path, key_names<Injection>(kInjectionKeys));
  if (!c.filling) fail(q.path(), "needs a filling section (particles are injected into its buffer zone)");
  Injection inj;
  inj.until = c.time.end;
  read_keys<Injection>(ctx, q, inj, kInjectionKeys);
  // centres at least R + gap from the walls and x = 0, at least 2R + gap upstream of x = d (docs/method.md)
  const double R = c.particles.radius, g = inj.min_gap, d = c.filling->buffer_length;
  check_packing(q.path("per_set"), inj.per_set, R, g, (d - 2 * R - g) - (R + g), c.height - 2 * (R + g),
                fmt::format("the buffer zone [0, {}] x [0, {}]", num(d), num(c.height)));
  c.particles.injection = inj;
}

// ---- random placement -----------------------------------------------------------------------

using sim::RandomPlacement;
const Key<RandomPlacement> kRandomKeys[] = {
    {.name = "count",
     .read = [](Context&, RandomPlacement& r, const YAML::Node& n,
                const std::string& p) { r.count = to_int_min(n, p, 1); },
     .write = [](const RandomPlacement& r) { return std::to_string(r.count); },
     .required = true},
    {.name = "region",  // default: the whole length (set before the keys are read)
     .read =
         [](Context& ctx, RandomPlacement& r, const YAML::Node& n, const std::string& p) {
           r.region = to_vec2(n, p);
           const double L = ctx.c.length;
           if (!(r.region[0] >= 0 && r.region[0] < r.region[1] && r.region[1] <= L))
             fail(p, fmt::format("must be [x0, x1] with 0 <= x0 < x1 <= domain.length = {}, got [{}, {}]",
                                 num(L), num(r.region[0]), num(r.region[1])));
         },
     .write = [](const RandomPlacement& r) { return vec(r.region); }},
    {.name = "seed",
     .read = [](Context&, RandomPlacement& r, const YAML::Node& n,
                const std::string& p) { r.seed = to_seed(n, p); },
     .write = [](const RandomPlacement& r) { return std::to_string(r.seed); }},
    {.name = "min_gap",
     .read = [](Context&, RandomPlacement& r, const YAML::Node& n,
                const std::string& p) { r.min_gap = non_negative(n, p); },
     .write = [](const RandomPlacement& r) { return num(r.min_gap); }},
};

void read_random(Context& ctx, Case& c, const YAML::Node& node, const std::string& path) {
  const Map q(node, path, key_names<RandomPlacement>(kRandomKeys));
  RandomPlacement r;
  r.region = {0, c.length};
  read_keys<RandomPlacement>(ctx, q, r, kRandomKeys);
  const double R = c.particles.radius, g = r.min_gap;
  const double x0 = c.periodic_x ? r.region[0] : std::max(r.region[0], R + g);
  const double x1 = c.periodic_x ? r.region[1] : std::min(r.region[1], c.length - R - g);
  check_packing(q.path("count"), r.count, R, g, x1 - x0, c.height - 2 * (R + g),
                fmt::format("the region x in [{}, {}] (centres R + min_gap from the walls)", num(r.region[0]),
                            num(r.region[1])));
  c.particles.random = r;
}

// ---- repulsion ------------------------------------------------------------------------------

using sim::Repulsion;
bool enabled(const Repulsion& r) { return r.enabled; }
const Key<Repulsion> kRepulsionKeys[] = {
    {.name = "enabled",
     .read = [](Context&, Repulsion& r, const YAML::Node& n,
                const std::string& p) { r.enabled = to_bool(n, p); },
     .write = [](const Repulsion& r) { return yes_no(r.enabled); }},
    {.name = "range",
     .read = [](Context&, Repulsion& r, const YAML::Node& n,
                const std::string& p) { r.range = r.enabled ? positive(n, p) : non_negative(n, p); },
     .write = [](const Repulsion& r) { return num(r.range); },
     .needed = enabled,
     .why = "required when repulsion is enabled (gap below which it acts)"},
    {.name = "strength",
     .read = [](Context&, Repulsion& r, const YAML::Node& n,
                const std::string& p) { r.strength = r.enabled ? positive(n, p) : non_negative(n, p); },
     .write = [](const Repulsion& r) { return num(r.strength); },
     .needed = enabled,
     .why = "required when repulsion is enabled (force scale)"},
};

// ---- lubrication ----------------------------------------------------------------------------

using sim::LubricationSpec;
const Key<LubricationSpec> kLubricationKeys[] = {
    {.name = "enabled",
     .read = [](Context&, LubricationSpec& l, const YAML::Node& n,
                const std::string& p) { l.enabled = to_bool(n, p); },
     .write = [](const LubricationSpec& l) { return yes_no(l.enabled); }},
    {.name = "cutoff",  // the gap below which it acts, in units of the (smaller) radius
     .read =
         [](Context&, LubricationSpec& l, const YAML::Node& n, const std::string& p) {
           l.cutoff = to_double(n, p);
           if (!(l.cutoff > 0))
             fail(p,
                  "must be a number > 0 (the gap below which lubrication acts, in units of the particle "
                  "radius), got " +
                      num(l.cutoff));
         },
     .write = [](const LubricationSpec& l) { return num(l.cutoff); }},
};

// ---- listed particles -----------------------------------------------------------------------

using sim::ParticleSpec;
bool prescribed(const ParticleSpec& s) { return s.motion == sim::Motion::prescribed; }
void only_prescribed(const ParticleSpec& s, const std::string& path) {
  if (!prescribed(s))
    fail(path, "only allowed with motion: prescribed (a free particle's motion is computed)");
}
const Key<ParticleSpec> kListedKeys[] = {
    {.name = "x",
     .read = [](Context&, ParticleSpec& s, const YAML::Node& n,
                const std::string& p) { s.x = to_double(n, p); },
     .write = [](const ParticleSpec& s) { return num(s.x); },
     .required = true},
    {.name = "y",
     .read = [](Context&, ParticleSpec& s, const YAML::Node& n,
                const std::string& p) { s.y = to_double(n, p); },
     .write = [](const ParticleSpec& s) { return num(s.y); },
     .required = true},
    {.name = "radius",  // default: particles.radius
     .read = [](Context& ctx, ParticleSpec& s, const YAML::Node& n,
                const std::string& p) { s.radius = radius(ctx.c, n, p); },
     .write = [](const ParticleSpec& s) { return s.radius ? num(*s.radius) : ""; }},
    {.name = "motion",
     .read = [](Context&, ParticleSpec& s, const YAML::Node& n,
                const std::string& p) { s.motion = to_choice(n, p, kMotions); },
     .write = [](const ParticleSpec& s) { return spelling(kMotions, s.motion); }},
    {.name = "velocity",
     .read =
         [](Context&, ParticleSpec& s, const YAML::Node& n, const std::string& p) {
           only_prescribed(s, p);
           s.velocity = to_vec2(n, p);
         },
     .write = [](const ParticleSpec& s) { return prescribed(s) ? vec(s.velocity) : ""; }},
    {.name = "omega",
     .read =
         [](Context&, ParticleSpec& s, const YAML::Node& n, const std::string& p) {
           only_prescribed(s, p);
           s.omega = to_double(n, p);
         },
     .write = [](const ParticleSpec& s) { return prescribed(s) ? num(s.omega) : ""; }},
};

void read_list(Context& ctx, Case& c, const YAML::Node& list, const std::string& path) {
  if (!list.IsSequence())
    fail(path, "expected a list of particles [{x: ..., y: ...}, ...], got " + describe(list));
  auto& p = c.particles;
  const double R = p.radius;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Map q(list[i], index(path, i), key_names<ParticleSpec>(kListedKeys));
    ParticleSpec s;
    read_keys<ParticleSpec>(ctx, q, s, kListedKeys);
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
      const particles::Circle sa{a.radius.value_or(R)}, sb{b.radius.value_or(R)};
      const auto s = particles::separation({a.x, a.y}, {b.x, b.y}, c.periodic_x ? c.length : 0);
      if (particles::closer_than(sa, sb, s, 0))
        fail(index(path, j), fmt::format("overlaps particles.list[{}]: centre distance {} < sum of radii {}",
                                         i, num(s.distance), num(sa.radius + sb.radius)));
    }
  }
}

std::string write_list(const Case& c) {
  if (c.particles.list.empty()) return "[]";
  std::string out;
  for (const auto& s : c.particles.list) out += "\n    - " + flow<ParticleSpec>(s, kListedKeys);
  return out;
}

// ---- the section ----------------------------------------------------------------------------

/// collocation_points in [3, max]: max = max(64, ⌈32 R / h_e⌉) for the largest ring, about four
/// points per element it crosses once that is more than 64 (the default ⌈8 R / h_e⌉ is about one per
/// element crossed; past about two the rank rule drops the extra points, docs/decisions.md), so that a
/// count the memory cannot hold is refused with the mesh it is tied to, and a coarsened case keeps
/// its count.
void check_collocation_points(const Case& c, const std::string& given) {
  if (!c.particles.collocation_points) return;
  double R = c.particles.radius;
  for (const auto& s : c.particles.list) R = std::max(R, s.radius.value_or(c.particles.radius));
  const double he = std::min(c.length / c.nx, c.height / c.ny);
  const double bound = std::ceil(32 * R / he - 1e-9);
  const int max = bound > 1 << 30 ? 1 << 30 : std::max(64, static_cast<int>(bound));
  const int m = *c.particles.collocation_points;
  if (m < 3 || m > max)
    fail("particles.collocation_points",
         fmt::format("must be an integer in [3, {}] on this mesh (64, or about four points per element a "
                     "ring of radius {} crosses, 32 R / h_e with h_e = {}, where that is more), got {}",
                     max, num(R), num(he), given));
}

const Key<Case> kParticleKeys[] = {
    {.name = "radius",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.particles.radius = radius(c, n, p); },
     .write = [](const Case& c) { return num(c.particles.radius); }},
    {.name = "collocation_points",  // default: ⌈8 R / h_e⌉, resolved by the simulation
     .read =
         [](Context&, Case& c, const YAML::Node& n, const std::string& p) {
           // the range is checked against the mesh and the radii once the section is read
           c.particles.collocation_points = static_cast<int>(
               std::clamp<long long>(to_integer(n, p), -1, 1 << 30));  // 2^30: beyond any bound
         },
     .write =
         [](const Case& c) {
           return c.particles.collocation_points ? std::to_string(*c.particles.collocation_points) : "";
         },
     .comment =
         [](const Case&) {
           return std::string("collocation_points: default, ceil(8 R / h_e) (about one per element crossed)");
         }},
    {.name = "collocation_retraction",  // default: α(R / h_x, M), particles/retraction.h
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.particles.collocation_retraction = to_double(n, p); },
     .write =
         [](const Case& c) {
           return c.particles.collocation_retraction ? num(*c.particles.collocation_retraction) : "";
         },
     .comment =
         [](const Case& c) {
           const double hx = c.length / c.nx, R = c.particles.radius;
           const double hy = mesh::row_sizes(c.ny, c.height, c.wall_cell).hy_max;
           const int m =
               c.particles.collocation_points.value_or(particles::default_collocation_points(R, hx, hy));
           return fmt::format(
               "collocation_retraction: default, alpha(R / h_x, M) as measured (docs/decisions.md): {} "
               "for R = {}, M = {}",
               num(particles::default_collocation_retraction(R / hx, m)), num(R), m);
         }},
    {.name = "injection",
     .read = read_injection,
     .write =
         [](const Case& c) {
           return c.particles.injection ? flow<Injection>(*c.particles.injection, kInjectionKeys) : "";
         }},
    {.name = "random",
     .read = read_random,
     .write =
         [](const Case& c) {
           return c.particles.random ? flow<RandomPlacement>(*c.particles.random, kRandomKeys) : "";
         }},
    {.name = "repulsion",
     .read =
         [](Context& ctx, Case& c, const YAML::Node& n, const std::string& p) {
           read_mapping<Repulsion>(ctx, n, p, c.particles.repulsion, kRepulsionKeys);
         },
     .write = [](const Case& c) { return flow<Repulsion>(c.particles.repulsion, kRepulsionKeys); }},
    {.name = "lubrication",
     .read =
         [](Context& ctx, Case& c, const YAML::Node& n, const std::string& p) {
           read_mapping<LubricationSpec>(ctx, n, p, c.particles.lubrication, kLubricationKeys);
         },
     .write = [](const Case& c) { return flow<LubricationSpec>(c.particles.lubrication, kLubricationKeys); }},
    {.name = "list", .read = read_list, .write = write_list},
};

/// The points of every ring, at R − α h_x, between the centre and 2R: |α| h_x < R for each radius.
void check_retraction(const Case& c, const Map& m) {
  const auto& p = c.particles;
  if (!p.collocation_retraction) return;
  const double alpha = *p.collocation_retraction, hx = c.length / c.nx;
  double r_min = p.injection || p.random ? p.radius : std::numeric_limits<double>::infinity();
  for (const auto& s : p.list) r_min = std::min(r_min, s.radius.value_or(p.radius));
  if (std::isfinite(r_min) && !(std::abs(alpha) * hx < r_min))
    fail(m.path("collocation_retraction"),
         fmt::format("must satisfy |alpha| h_x < R for every particle (the points at R - alpha h_x, h_x = "
                     "domain.length / mesh.nx = {}, smallest R = {}): |alpha| < {}, got {}",
                     num(hx), num(r_min), num(r_min / hx), num(alpha)));
}

}  // namespace

void read_particles(Context& ctx, const YAML::Node& node) {
  const Map m(node, "particles", key_names<Case>(kParticleKeys));
  ctx.c.particles.given = true;
  read_keys<Case>(ctx, m, ctx.c, kParticleKeys);
  check_retraction(ctx.c, m);
  if (m.has("collocation_points")) check_collocation_points(ctx.c, m["collocation_points"].Scalar());
}

std::string write_particles(const Case& c) {
  if (!c.particles.given) return "# particles: none\n";
  return "particles:\n" + block<Case>(c, kParticleKeys, "  ");
}

}  // namespace moldfill::io::schema
