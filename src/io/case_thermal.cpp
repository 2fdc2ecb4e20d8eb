// The case file's thermal section (io/case_schema.h; docs/method.md §7) and the thermal condition
// of a boundary segment.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "io/case_schema.h"

namespace moldfill::io::schema {

namespace {

using thermal::ThermalSpec;

inline constexpr Spelling<thermal::DryWallsThermal> kDryWallsThermal[] = {
    {"insulated", thermal::DryWallsThermal::insulated}, {"walls", thermal::DryWallsThermal::walls}};
inline constexpr Spelling<thermal::ThermalBcType> kThermalBcTypes[] = {
    {"temperature", thermal::ThermalBcType::temperature},
    {"insulated", thermal::ThermalBcType::insulated},
    {"outflow", thermal::ThermalBcType::outflow}};
inline constexpr Spelling<bool> kShiftModels[] = {{"exponential", true}, {"none", false}};

/// θ in [0, 1] (the melt's and the mold's temperatures bound every boundary and initial value).
double unit_interval(const YAML::Node& n, const std::string& p) {
  const double v = to_double(n, p);
  if (!(v >= 0 && v <= 1))
    fail(p, "must be in [0, 1] (θ = (T − T_wall)/(T_melt − T_wall): 0 the mold, 1 the melt), got " + num(v));
  return v;
}

/// A positive number or .inf.
double positive_or_inf(const YAML::Node& n, const std::string& p) {
  if (n.IsScalar() && (n.Scalar() == ".inf" || n.Scalar() == ".Inf" || n.Scalar() == ".INF"))
    return std::numeric_limits<double>::infinity();
  if (!n.IsScalar()) fail(p, "expected a positive number or .inf, got " + describe(n));
  const double v = to_double(n, p);
  if (!(v > 0)) fail(p, "must be > 0 or .inf (θ = 0 on the wall), got " + num(v));
  return v;
}
std::string num_or_inf(double v) { return std::isinf(v) ? ".inf" : num(v); }

const Key<ThermalSpec> kWallKeys[] = {
    {.name = "biot",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.biot = positive_or_inf(n, p); },
     .write = [](const ThermalSpec& t) { return num_or_inf(t.biot); }},
};
const Key<ThermalSpec> kAirKeys[] = {
    {.name = "conductivity",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.air_conductivity = positive(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.air_conductivity); }},
    {.name = "capacity",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.air_capacity = positive(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.air_capacity); }},
    {.name = "initial",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.air_initial = unit_interval(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.air_initial); }},
};
const Key<ThermalSpec> kParticleKeys[] = {
    {.name = "conductivity",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.particle_conductivity = positive(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.particle_conductivity); }},
    {.name = "capacity",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.particle_capacity = positive(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.particle_capacity); }},
};
const Key<ThermalSpec> kShiftKeys[] = {
    {.name = "model",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.shift.exponential = to_choice(n, p, kShiftModels); },
     .write = [](const ThermalSpec& t) { return spelling(kShiftModels, t.shift.exponential); },
     .required = true},
    {.name = "b",
     .read =
         [](Context&, ThermalSpec& t, const YAML::Node& n, const std::string& p) {
           if (!t.shift.exponential) fail(p, "only allowed with model exponential");
           t.shift.b = non_negative(n, p);
           if (t.shift.b > 50)
             fail(p,
                  "must be in [0, 50] (a_T = exp(-b (θ - 1)) spans e^b between the melt and the mold), got " +
                      num(t.shift.b));
         },
     .write = [](const ThermalSpec& t) { return t.shift.exponential ? num(t.shift.b) : ""; },
     .needed = [](const ThermalSpec& t) { return t.shift.exponential; },
     .why = "required for model exponential"},
};

const Key<ThermalSpec> kNoFlowKeys[] = {
    {.name = "temperature",
     .read =
         [](Context&, ThermalSpec& t, const YAML::Node& n, const std::string& p) {
           const double v = to_double(n, p);
           const double w = thermal::NoFlow::half_width;
           if (!(v > w && v < 1 - w))
             fail(p, "must be in (" + num(w) + ", " + num(1 - w) +
                         ") (θ_nf, the no-flow temperature between the mold at 0 and the melt at 1; the "
                         "viscosity is blended over θ_nf ± " +
                         num(w) + "), got " + num(v));
           t.no_flow.temperature = v;
         },
     .write = [](const ThermalSpec& t) { return num(t.no_flow.temperature); },
     .required = true},
    {.name = "viscosity_ratio",
     .read =
         [](Context&, ThermalSpec& t, const YAML::Node& n, const std::string& p) {
           const double v = to_double(n, p);
           if (!(v >= 1 && v <= 1e12))
             fail(p, "must be in [1, 1e12] (the frozen melt's viscosity over the melt's), got " + num(v));
           t.no_flow.viscosity_ratio = v;
         },
     .write = [](const ThermalSpec& t) { return num(t.no_flow.viscosity_ratio); },
     .required = true},
};

const Key<ThermalSpec> kThermalKeys[] = {
    {.name = "peclet",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.peclet = positive(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.peclet); },
     .required = true},
    {.name = "brinkman",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.brinkman = non_negative(n, p); },
     .write = [](const ThermalSpec& t) { return num(t.brinkman); }},
    {.name = "walls",
     .read = [](Context& ctx, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { read_mapping<ThermalSpec>(ctx, n, p, t, kWallKeys); },
     .write = [](const ThermalSpec& t) { return flow<ThermalSpec>(t, kWallKeys); }},
    {.name = "dry_walls",
     .read = [](Context&, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { t.dry_walls = to_choice(n, p, kDryWallsThermal); },
     .write = [](const ThermalSpec& t) { return spelling(kDryWallsThermal, t.dry_walls); }},
    {.name = "air",
     .read = [](Context& ctx, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { read_mapping<ThermalSpec>(ctx, n, p, t, kAirKeys); },
     .write = [](const ThermalSpec& t) { return flow<ThermalSpec>(t, kAirKeys); }},
    {.name = "particles",
     .read = [](Context& ctx, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { read_mapping<ThermalSpec>(ctx, n, p, t, kParticleKeys); },
     .write = [](const ThermalSpec& t) { return flow<ThermalSpec>(t, kParticleKeys); }},
    {.name = "shift",
     .read = [](Context& ctx, ThermalSpec& t, const YAML::Node& n,
                const std::string& p) { read_mapping<ThermalSpec>(ctx, n, p, t, kShiftKeys); },
     .write = [](const ThermalSpec& t) { return flow<ThermalSpec>(t, kShiftKeys); }},
    {.name = "no_flow",
     .read =
         [](Context& ctx, ThermalSpec& t, const YAML::Node& n, const std::string& p) {
           t.no_flow.enabled = true;
           read_mapping<ThermalSpec>(ctx, n, p, t, kNoFlowKeys);
         },
     .write = [](const ThermalSpec& t) { return t.no_flow.enabled ? flow<ThermalSpec>(t, kNoFlowKeys) : ""; },
     .comment = [](const ThermalSpec&) { return std::string("no_flow: none (no frozen layer)"); }},
    {.name = "stations",
     .read =
         [](Context& ctx, ThermalSpec& t, const YAML::Node& n, const std::string& p) {
           if (!n.IsSequence() || n.size() == 0)
             fail(p, "expected a non-empty list of x positions [x0, x1, ...], got " + describe(n));
           for (std::size_t i = 0; i < n.size(); ++i) {
             const double x = to_double(n[i], index(p, i));
             if (!(x >= 0 && x <= ctx.c.length))
               fail(index(p, i), "x = " + num(x) + " is outside the domain [0, " + num(ctx.c.length) + "]");
             if (i > 0 && !(x > t.stations.back()))
               fail(index(p, i),
                    "the stations must increase, got " + num(x) + " after " + num(t.stations.back()));
             t.stations.push_back(x);
           }
         },
     .write =
         [](const ThermalSpec& t) {
           std::string r;
           for (double x : t.stations) r += (r.empty() ? "" : ", ") + num(x);
           return t.stations.empty() ? r : "[" + r + "]";
         },
     .comment =
         [](const ThermalSpec&) {
           return std::string("stations: default (every unit of length past the buffer zone)");
         }},
};

const Key<thermal::ThermalBc> kSegmentThermalKeys[] = {
    {.name = "type",
     .read = [](Context&, thermal::ThermalBc& b, const YAML::Node& n,
                const std::string& p) { b.type = to_choice(n, p, kThermalBcTypes); },
     .write = [](const thermal::ThermalBc& b) { return spelling(kThermalBcTypes, b.type); },
     .required = true},
    {.name = "value",
     .read =
         [](Context&, thermal::ThermalBc& b, const YAML::Node& n, const std::string& p) {
           if (b.type != thermal::ThermalBcType::temperature)
             fail(p, "only allowed with type temperature (this segment is " +
                         spelling(kThermalBcTypes, b.type) + ")");
           b.value = unit_interval(n, p);
         },
     .write =
         [](const thermal::ThermalBc& b) {
           return b.type == thermal::ThermalBcType::temperature ? num(b.value) : "";
         },
     .needed = [](const thermal::ThermalBc& b) { return b.type == thermal::ThermalBcType::temperature; },
     .why = "required for type temperature: θ on the segment, in [0, 1]"},
};

}  // namespace

void read_thermal(Context& ctx, const YAML::Node& node) {
  ThermalSpec t;
  read_mapping<ThermalSpec>(ctx, node, "thermal", t, kThermalKeys);
  ctx.c.thermal = t;
}

std::string write_thermal(const sim::Case& c) {
  if (!c.thermal) return "# thermal: none (isothermal)\n";
  const auto& t = *c.thermal;
  const double b = t.shift.exponential ? t.shift.b : 0.0;
  return "thermal:\n" +
         fmt::format(
             "  # Pe = {}, Br = {}, b = {}, Nahme number Na = b Br = {} (viscous heating's effect on "
             "the viscosity; the melt's diffusion time H^2/kappa is Pe in units of H/U)\n",
             num(t.peclet), num(t.brinkman), num(b), num(b * t.brinkman)) +
         block<ThermalSpec>(t, kThermalKeys, "  ");
}

thermal::ThermalBc read_segment_thermal(Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!ctx.c.thermal)
    fail(path, "a segment's thermal condition needs a thermal section (the case is isothermal without one)");
  thermal::ThermalBc b;
  read_mapping<thermal::ThermalBc>(ctx, node, path, b, kSegmentThermalKeys);
  return b;
}

std::string write_segment_thermal(const thermal::ThermalBc& b) {
  return flow<thermal::ThermalBc>(b, kSegmentThermalKeys);
}

}  // namespace moldfill::io::schema
