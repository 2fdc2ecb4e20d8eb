// The case file's sections (io/case_schema.h), each a table of keys read and written by the same
// rows, and the top-level table that orders them; the rules across sections (ill-posed boundaries,
// intervals against dt) run after their sections are read.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "io/case_file.h"
#include "io/case_schema.h"
#include "mesh/Grid.h"

namespace moldfill::io::schema {

namespace {

/// The finest wall row against the height: the upper rows' edges are height − y, so a row below
/// about 1e-16 of the height vanishes there; 1e-9 keeps them to ~1e-7 relative.
constexpr double kMinWallCellFraction = 1e-9;

using sim::Case;

std::string yes_no(bool b) { return b ? "true" : "false"; }

// ---- domain, mesh, air, time, solver --------------------------------------------------------

const Key<Case> kDomainKeys[] = {
    {.name = "length",
     .read = [](Context&, Case& c, const YAML::Node& n, const std::string& p) { c.length = positive(n, p); },
     .write = [](const Case& c) { return num(c.length); },
     .required = true},
    {.name = "height",
     .read = [](Context&, Case& c, const YAML::Node& n, const std::string& p) { c.height = positive(n, p); },
     .write = [](const Case& c) { return num(c.height); },
     .required = true},
    {.name = "periodic_x",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.periodic_x = to_bool(n, p); },
     .write = [](const Case& c) { return yes_no(c.periodic_x); }},
};

const Key<Case> kMeshKeys[] = {
    {.name = "nx",
     .read =
         [](Context&, Case& c, const YAML::Node& n, const std::string& p) {
           c.nx = to_int_min(n, p, 1);
           if (c.periodic_x && c.nx < 2)
             fail(p, fmt::format(
                         "must be >= 2 with domain.periodic_x (an element must not wrap onto itself), got {}",
                         c.nx));
         },
     .write = [](const Case& c) { return std::to_string(c.nx); },
     .required = true},
    {.name = "ny",
     .read = [](Context&, Case& c, const YAML::Node& n, const std::string& p) { c.ny = to_int_min(n, p, 1); },
     .write = [](const Case& c) { return std::to_string(c.ny); },
     .required = true},
    {.name = "wall_cell",
     .read =
         [](Context&, Case& c, const YAML::Node& n, const std::string& p) {
           const double h0 = positive(n, p), uniform = c.height / c.ny;
           if (h0 * c.ny > c.height * (1 + 1e-12))
             fail(p,
                  fmt::format("must be <= domain.height / mesh.ny = {} (graded rows are finer at the walls "
                              "than uniform rows, never coarser), got {}",
                              num(uniform), num(h0)));
           if (c.ny <= 2 && h0 * c.ny < c.height * (1 - 1e-12))
             fail(p, fmt::format("mesh.ny = {} has no row between the wall rows to grow: graded rows need "
                                 "mesh.ny >= 3 (or wall_cell = domain.height / mesh.ny = {}), got {}",
                                 c.ny, num(uniform), num(h0)));
           // the upper rows are height − (the lower edges): a wall row below the height's round-off
           // would vanish there (domain.height 1e20 with wall_cell 0.005: rows of height 0)
           if (h0 < c.height * kMinWallCellFraction)
             fail(p, fmt::format("must be at least domain.height × {:g} = {:.3g}: finer wall rows are lost "
                                 "in the round-off of the upper rows' edges (height − y), got {}",
                                 kMinWallCellFraction, c.height * kMinWallCellFraction, num(h0)));
           c.wall_cell = h0;
         },
     .write = [](const Case& c) { return c.wall_cell ? num(*c.wall_cell) : std::string(); }},
};

/// On graded rows, the comment line after `mesh:` that `moldfill check` and case.yaml show: the ratio,
/// the rows' range and the worst aspect ratio.
std::string graded_rows_note(const Case& c) {
  if (!c.wall_cell) return "";
  const mesh::Grid g(c.nx, c.ny, c.length, c.height, c.periodic_x, c.wall_cell);
  if (!g.graded()) return "";
  const double thin = g.hx() / g.hy_min(), tall = g.hy_max() / g.hx();
  return fmt::format(
      "# graded rows: ratio {:.6g}, rows from {:.6g} at the walls to {:.6g} at the centre line, h_x = "
      "{:.6g}, "
      "worst aspect ratio {:.3g} ({})\n",
      g.ratio(), g.hy_min(), g.hy_max(), g.hx(), std::max(thin, tall),
      thin >= tall ? "h_x / wall row" : "centre row / h_x");
}

const Key<Case> kAirKeys[] = {
    {.name = "viscosity",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.air_viscosity = positive(n, p); },
     .write = [](const Case& c) { return num(c.air_viscosity); },
     .required = true},
};

const Key<Case> kTimeKeys[] = {
    {.name = "dt",
     .read = [](Context&, Case& c, const YAML::Node& n, const std::string& p) { c.time.dt = positive(n, p); },
     .write = [](const Case& c) { return num(c.time.dt); }},
    {.name = "end",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.time.end = non_negative(n, p); },
     .write = [](const Case& c) { return num(c.time.end); }},
};

const Key<Case> kSolverKeys[] = {
    {.name = "linear",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.solver.linear = to_choice(n, p, kLinearSolvers); },
     .write = [](const Case& c) { return spelling(kLinearSolvers, c.solver.linear); }},
    {.name = "picard_tol",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.solver.picard_tol = positive(n, p); },
     .write = [](const Case& c) { return num(c.solver.picard_tol); }},
    {.name = "picard_max_iter",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.solver.picard_max_iter = to_int_min(n, p, 1); },
     .write = [](const Case& c) { return std::to_string(c.solver.picard_max_iter); }},
    {.name = "reuse",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.solver.reuse = to_choice(n, p, kReuse); },
     .write = [](const Case& c) { return spelling(kReuse, c.solver.reuse); }},
    {.name = "phi_limiter",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.solver.phi_limiter = to_bool(n, p); },
     .write = [](const Case& c) { return yes_no(c.solver.phi_limiter); }},
    {.name = "energy",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.solver.energy_cg = to_choice(n, p, kEnergySolver); },
     .write = [](const Case& c) { return spelling(kEnergySolver, c.solver.energy_cg); }},
};

// ---- fluid: one table per law, named by the law's name() --------------------------------------

/// η∞ ∈ [0, η0]: the viscosity falls from η0 to η∞ with the shear rate (η0 is read first).
template <class Law>
void read_eta_inf(Context&, Law& f, const YAML::Node& n, const std::string& p) {
  f.eta_inf = non_negative(n, p);
  if (f.eta_inf > f.eta0)
    fail(p, fmt::format("must be in [0, eta0] = [0, {}], got {}", num(f.eta0), num(f.eta_inf)));
}
/// 0 < n <= 1: shear-thinning (n = 1 is the Newtonian limit). n > 1 (shear-thickening) makes η
/// grow without bound, outside the polymer melts this program is for and with no convergence
/// guarantee for the Picard loop; n <= 0 makes the shear stress decrease with the shear rate
/// (ill-posed for η∞ = 0).
template <class Law>
void read_thinning_index(Context&, Law& f, const YAML::Node& n, const std::string& p) {
  f.n = to_double(n, p);
  if (!(f.n > 0 && f.n <= 1)) fail(p, "must be in (0, 1] (shear-thinning), got " + num(f.n));
}
/// The `model` key: checked before the table is read, written as the law's name().
template <class Law>
constexpr Key<Law> model_key() {
  return {.name = "model",
          .read = [](Context&, Law&, const YAML::Node&, const std::string&) {},
          .write = [](const Law&) { return std::string(Law::name()); }};
}
/// A number of the law, required, read by reader (positive, ...).
template <class Law, double Law::*member, double (*reader)(const YAML::Node&, const std::string&)>
constexpr Key<Law> law_key(const char* name) {
  return {
      .name = name,
      .read = [](Context&, Law& f, const YAML::Node& n, const std::string& p) { f.*member = reader(n, p); },
      .write = [](const Law& f) { return num(f.*member); },
      .required = true};
}

using rheology::CarreauYasuda;
using rheology::Cross;
using rheology::Newtonian;
using rheology::PowerLaw;

const Key<Newtonian> kNewtonianKeys[] = {model_key<Newtonian>(),
                                         law_key<Newtonian, &Newtonian::viscosity, positive>("viscosity")};
const Key<CarreauYasuda> kCarreauYasudaKeys[] = {
    model_key<CarreauYasuda>(),
    law_key<CarreauYasuda, &CarreauYasuda::eta0, positive>("eta0"),
    {.name = "eta_inf",
     .read = read_eta_inf<CarreauYasuda>,
     .write = [](const CarreauYasuda& f) { return num(f.eta_inf); }},
    law_key<CarreauYasuda, &CarreauYasuda::lambda, positive>("lambda"),
    {.name = "n",
     .read = read_thinning_index<CarreauYasuda>,
     .write = [](const CarreauYasuda& f) { return num(f.n); },
     .required = true},
    law_key<CarreauYasuda, &CarreauYasuda::a, positive>("a")};
const Key<Cross> kCrossKeys[] = {
    model_key<Cross>(),
    law_key<Cross, &Cross::eta0, positive>("eta0"),
    {.name = "eta_inf", .read = read_eta_inf<Cross>, .write = [](const Cross& f) { return num(f.eta_inf); }},
    law_key<Cross, &Cross::lambda, positive>("lambda"),
    {.name = "n",
     .read = read_thinning_index<Cross>,
     .write = [](const Cross& f) { return num(f.n); },
     .required = true}};
const Key<PowerLaw> kPowerLawKeys[] = {
    model_key<PowerLaw>(),
    law_key<PowerLaw, &PowerLaw::k, positive>("k"),
    law_key<PowerLaw, &PowerLaw::n, positive>("n"),
    {.name = "shear_rate_min",
     .read = [](Context&, PowerLaw& f, const YAML::Node& n,
                const std::string& p) { f.shear_rate_min = positive(n, p); },
     .write = [](const PowerLaw& f) { return num(f.shear_rate_min); }}};

std::span<const Key<Newtonian>> keys_of(const Newtonian&) { return kNewtonianKeys; }
std::span<const Key<CarreauYasuda>> keys_of(const CarreauYasuda&) { return kCarreauYasudaKeys; }
std::span<const Key<Cross>> keys_of(const Cross&) { return kCrossKeys; }
std::span<const Key<PowerLaw>> keys_of(const PowerLaw&) { return kPowerLawKeys; }

/// One entry per alternative of rheology::FluidModel, in its order.
struct FluidLaw {
  std::string_view name;
  std::vector<std::string> (*keys)();
  rheology::FluidModel (*read)(Context& ctx, const YAML::Node& node);
};
template <class Law>
FluidLaw fluid_law() {
  return {Law::name(), [] { return key_names(keys_of(Law{})); },
          [](Context& ctx, const YAML::Node& node) -> rheology::FluidModel {
            Law law;
            const std::string model(Law::name());
            read_mapping(ctx, node, "fluid", law, keys_of(law), "not a key of model " + model,
                         "required for model " + model);
            return law;
          }};
}
template <class... Laws>
std::vector<FluidLaw> fluid_laws(const std::variant<Laws...>*) {
  return {fluid_law<Laws>()...};
}
const std::vector<FluidLaw>& laws() {
  static const std::vector<FluidLaw> all = fluid_laws(static_cast<const rheology::FluidModel*>(nullptr));
  return all;
}

void read_fluid(Context& ctx, const YAML::Node& node) {
  std::vector<std::string> names;
  for (const auto& l : laws()) names.emplace_back(l.name);
  if (!node.IsMap()) fail("fluid", "expected a mapping {model: ..., ...}, got " + describe(node));
  if (!node["model"]) fail("fluid.model", "required key is missing; one of " + list_str(names));
  const std::string model = node["model"].IsScalar() ? node["model"].Scalar() : "";
  for (const auto& l : laws())
    if (l.name == model) {
      ctx.c.fluid = l.read(ctx, node);
      return;
    }
  fail("fluid.model", "must be one of " + list_str(names) + ", got " + describe(node["model"]));
}

std::string write_fluid(const rheology::FluidModel& f) {
  return std::visit([](const auto& law) { return flow(law, keys_of(law)); }, f);
}

// ---- filling --------------------------------------------------------------------------------

using sim::Filling;
const Key<Filling> kFillingKeys[] = {
    {.name = "inlet_velocity",
     .read = [](Context&, Filling& f, const YAML::Node& n,
                const std::string& p) { f.inlet_velocity = positive(n, p); },
     .write = [](const Filling& f) { return num(f.inlet_velocity); }},
    {.name = "buffer_length",  // checked with its default below
     .read = [](Context&, Filling& f, const YAML::Node& n,
                const std::string& p) { f.buffer_length = to_double(n, p); },
     .write = [](const Filling& f) { return num(f.buffer_length); }},
    {.name = "initial_fill_length",
     .read =
         [](Context& ctx, Filling& f, const YAML::Node& n, const std::string& p) {
           const double l = to_double(n, p), L = ctx.c.length;
           if (!(l >= 0 && l <= L))
             fail(p, fmt::format("must be in [0, domain.length] = [0, {}], got {}", num(L), num(l)));
           f.initial_fill_length = l;
         },
     .write = [](const Filling& f) { return f.initial_fill_length ? num(*f.initial_fill_length) : ""; },
     .comment =
         [](const Filling& f) {
           return "initial_fill_length: " + num(f.fill_length()) + "  (default: buffer_length)";
         }},
    {.name = "dry_walls",
     .read = [](Context&, Filling& f, const YAML::Node& n,
                const std::string& p) { f.dry_walls = to_choice(n, p, kDryWalls); },
     .write = [](const Filling& f) { return spelling(kDryWalls, f.dry_walls); }},
};

void read_filling(Context& ctx, const YAML::Node& node) {
  Case& c = ctx.c;
  const Map m(node, "filling", key_names<Filling>(kFillingKeys));
  if (c.periodic_x)
    fail("filling",
         "cannot be combined with domain.periodic_x: true (the filling problem has an inlet and an outlet)");
  Filling f;
  read_keys<Filling>(ctx, m, f, kFillingKeys);
  if (!(f.buffer_length > 0 && f.buffer_length < c.length))
    fail(m.path("buffer_length"),
         fmt::format("must be in (0, domain.length) = (0, {}), got {}", num(c.length), num(f.buffer_length)));
  c.filling = f;
}

// ---- output ---------------------------------------------------------------------------------

std::array<double, 2> read_point(const Case& c, const YAML::Node& n, const std::string& path) {
  const auto p = to_vec2(n, path);
  if (!(p[0] >= 0 && p[0] <= c.length && p[1] >= 0 && p[1] <= c.height))
    fail(path, fmt::format("point ({}, {}) is outside the domain [0, {}] x [0, {}]", num(p[0]), num(p[1]),
                           num(c.length), num(c.height)));
  return p;
}

using sim::LineProbe;
const Key<LineProbe> kLineKeys[] = {
    {.name = "from",
     .read = [](Context& ctx, LineProbe& l, const YAML::Node& n,
                const std::string& p) { l.from = read_point(ctx.c, n, p); },
     .write = [](const LineProbe& l) { return vec(l.from); },
     .required = true},
    {.name = "to",
     .read = [](Context& ctx, LineProbe& l, const YAML::Node& n,
                const std::string& p) { l.to = read_point(ctx.c, n, p); },
     .write = [](const LineProbe& l) { return vec(l.to); },
     .required = true},
    {.name = "n",
     .read = [](Context&, LineProbe& l, const YAML::Node& n,
                const std::string& p) { l.n = to_int_min(n, p, 2, 1000000); },
     .write = [](const LineProbe& l) { return std::to_string(l.n); },
     .required = true},
};

const Key<Case> kOutputKeys[] = {
    {.name = "interval",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.output.interval = positive(n, p); },
     .write = [](const Case& c) { return c.output.interval ? num(*c.output.interval) : ""; },
     .comment =
         [](const Case&) {
           return std::string("interval: default, the end time (outputs at t = 0 and at the end)");
         }},
    {.name = "fields",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.output.fields = to_bool(n, p); },
     .write = [](const Case& c) { return yes_no(c.output.fields); }},
    {.name = "figures",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.output.figures = to_bool(n, p); },
     .write = [](const Case& c) { return yes_no(c.output.figures); }},
    {.name = "checkpoint_interval",
     .read = [](Context&, Case& c, const YAML::Node& n,
                const std::string& p) { c.output.checkpoint_interval = positive(n, p); },
     .write =
         [](const Case& c) { return c.output.checkpoint_interval ? num(*c.output.checkpoint_interval) : ""; },
     .comment = [](const Case&) { return std::string("checkpoint_interval: none (no checkpoints)"); }},
    {.name = "probes",
     .read =
         [](Context&, Case& c, const YAML::Node& probes, const std::string& p) {
           if (!probes.IsSequence())
             fail(p, "expected a list of points [[x, y], ...], got " + describe(probes));
           for (std::size_t i = 0; i < probes.size(); ++i)
             c.output.probes.push_back(read_point(c, probes[i], index(p, i)));
         },
     .write =
         [](const Case& c) {
           std::string probes;
           for (const auto& p : c.output.probes) probes += (probes.empty() ? "" : ", ") + vec(p);
           return "[" + probes + "]";
         }},
    {.name = "lines",
     .read =
         [](Context& ctx, Case& c, const YAML::Node& lines, const std::string& p) {
           if (!lines.IsSequence())
             fail(p,
                  "expected a list of lines [{from: [x, y], to: [x, y], n: N}, ...], got " + describe(lines));
           for (std::size_t i = 0; i < lines.size(); ++i) {
             LineProbe l;
             read_mapping<LineProbe>(ctx, lines[i], index(p, i), l, kLineKeys);
             if (l.from == l.to) fail(join(index(p, i), "to"), "must differ from 'from', got the same point");
             c.output.lines.push_back(l);
           }
         },
     .write =
         [](const Case& c) {
           if (c.output.lines.empty()) return std::string("[]");
           std::string out;
           for (const auto& l : c.output.lines) out += "\n    - " + flow<LineProbe>(l, kLineKeys);
           return out;
         }},
};

// ---- the top level --------------------------------------------------------------------------

bool valid_name(const std::string& s) {
  if (s.empty() || s[0] == '.' || s.size() > 200) return false;
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '-' || c == '_' || c == '.'; });
}

void check_name(const std::string& name) {
  if (!valid_name(name))
    fail("name",
         "must be a non-empty name of letters, digits, '-', '_' and '.' (it names the output directory), "
         "got " +
             (name.empty() ? std::string("''") : name));
}

/// A top-level key: read when present, `absent` when not (required ones fail), written whole.
struct Section {
  const char* name;
  /// 0 before 1: time is read before filling and particles (injection.until defaults to time.end).
  int stage;
  void (*read)(Context& ctx, const YAML::Node& node);
  std::string (*write)(const Case& c);  ///< its lines of the resolved case
  bool required = false;
  void (*absent)(Context& ctx) = nullptr;
};

const Section kSections[] = {
    {.name = "name",
     .stage = 0,
     .read = [](Context& ctx, const YAML::Node& n) { check_name(ctx.c.name = to_string(n, "name")); },
     .write =
         [](const Case& c) {
           std::string lower = c.name;
           std::transform(lower.begin(), lower.end(), lower.begin(),
                          [](unsigned char ch) { return std::tolower(ch); });
           return "name: " + (lower == "null" ? "\"" + c.name + "\"" : c.name) + "\n";
         },
     .absent =
         [](Context& ctx) {  // the default name (the file's stem) was set before
           if (!valid_name(ctx.c.name))
             fail("name", "required key is missing (the default, the file name '" + ctx.c.name +
                              "', is not a valid name)");
         }},
    {.name = "domain",
     .stage = 0,
     .read = [](Context& ctx,
                const YAML::Node& n) { read_mapping<Case>(ctx, n, "domain", ctx.c, kDomainKeys); },
     .write = [](const Case& c) { return "domain: " + flow<Case>(c, kDomainKeys) + "\n"; },
     .required = true},
    {.name = "mesh",
     .stage = 0,
     .read =
         [](Context& ctx, const YAML::Node& n) {
           read_mapping<Case>(ctx, n, "mesh", ctx.c, kMeshKeys);
           if (static_cast<long long>(ctx.c.nx) * ctx.c.ny > 100'000'000)
             fail("mesh", fmt::format("nx * ny must be <= 1e8, got {} x {}", ctx.c.nx, ctx.c.ny));
         },
     .write = [](const Case& c) { return "mesh: " + flow<Case>(c, kMeshKeys) + "\n" + graded_rows_note(c); },
     .required = true},
    {.name = "fluid",
     .stage = 0,
     .read = read_fluid,
     .write = [](const Case& c) { return "fluid: " + write_fluid(c.fluid) + "\n"; },
     .required = true},
    {.name = "air",
     .stage = 0,
     .read = [](Context& ctx, const YAML::Node& n) { read_mapping<Case>(ctx, n, "air", ctx.c, kAirKeys); },
     .write = [](const Case& c) { return "air: " + flow<Case>(c, kAirKeys) + "\n"; }},
    {.name = "body_force",
     .stage = 0,
     .read = [](Context& ctx, const YAML::Node& n) { ctx.c.body_force = to_vec2(n, "body_force"); },
     .write = [](const Case& c) { return "body_force: " + vec(c.body_force) + "\n"; }},
    {.name = "filling",
     .stage = 1,
     .read = read_filling,
     .write =
         [](const Case& c) {
           return c.filling ? "filling:\n" + block<Filling>(*c.filling, kFillingKeys, "  ")
                            : std::string("# filling: none (the whole domain is fluid)\n");
         }},
    {.name = "boundaries",
     .stage = 1,
     .read = read_boundaries,
     .write = write_boundaries,
     .absent = default_boundaries},
    {.name = "particles", .stage = 1, .read = read_particles, .write = write_particles},
    // stage 0: the boundaries' segments read their thermal conditions against it
    {.name = "thermal", .stage = 0, .read = read_thermal, .write = write_thermal},
    {.name = "time",
     .stage = 0,
     .read = [](Context& ctx, const YAML::Node& n) { read_mapping<Case>(ctx, n, "time", ctx.c, kTimeKeys); },
     .write = [](const Case& c) { return "time: " + flow<Case>(c, kTimeKeys) + "\n"; }},
    {.name = "solver",
     .stage = 1,
     .read = [](Context& ctx,
                const YAML::Node& n) { read_mapping<Case>(ctx, n, "solver", ctx.c, kSolverKeys); },
     .write = [](const Case& c) { return "solver: " + flow<Case>(c, kSolverKeys) + "\n"; }},
    {.name = "output",
     .stage = 1,
     .read = [](Context& ctx,
                const YAML::Node& n) { read_mapping<Case>(ctx, n, "output", ctx.c, kOutputKeys); },
     .write = [](const Case& c) { return "output:\n" + block<Case>(c, kOutputKeys, "  "); }},
};

/// `interval` must be a whole multiple of dt within 1e-9 relative (docs/method.md).
void check_multiple(const std::string& path, double interval, double dt) {
  const double k = std::round(interval / dt);
  if (!(k <= static_cast<double>(sim::TimeSpec::max_steps)))
    fail(path, fmt::format("{} is {} steps of time.dt = {}; at most {} steps are allowed", num(interval),
                           num(k), num(dt), sim::TimeSpec::max_steps));
  if (k < 1 || std::abs(interval - k * dt) > 1e-9 * interval)
    fail(path, fmt::format("must be a whole multiple of time.dt = {}, got {} (= {} dt)", num(dt),
                           num(interval), num(interval / dt)));
}

}  // namespace

std::vector<std::string> fluid_keys(const std::string& model) {
  for (const auto& l : laws())
    if (l.name == model) return l.keys();
  return {};
}

Case parse_tree(const YAML::Node& root, const std::string& default_name) {
  if (!root.IsDefined() || root.IsNull()) fail("(top level)", "the case file is empty");
  std::vector<std::string> names;
  for (const auto& s : kSections) names.push_back(s.name);
  const Map m(root, "", names);
  Case c;
  c.name = default_name;
  Context ctx{c, c.given_keys};
  for (const int stage : {0, 1})
    for (const auto& s : kSections) {
      if (s.stage != stage) continue;
      if (m.has(s.name)) {
        ctx.given.insert(s.name);
        s.read(ctx, m[s.name]);
      } else if (s.required) {
        m.need(s.name);
      } else if (s.absent) {
        s.absent(ctx);
      }
    }
  // intervals against dt (docs/method.md); a steady case (end 0) has no steps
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

std::string dump(const Case& c) {
  std::string y = "# resolved case: every key with its value (moldfill check)\n";
  for (const auto& s : kSections) y += s.write(c);
  return y;
}

}  // namespace moldfill::io::schema

namespace moldfill::io {

std::string dump_case(const sim::Case& c) { return schema::dump(c); }

}  // namespace moldfill::io
