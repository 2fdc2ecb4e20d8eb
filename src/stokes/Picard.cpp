#include "stokes/Picard.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <chrono>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "stokes/QuadratureViscosity.h"

namespace moldfill::stokes {

namespace {

double velocity_change2(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double prev = b.empty() ? 0.0 : b[k];
    d2 += (a[k] - prev) * (a[k] - prev);
  }
  return d2;
}
double norm2(std::span<const double> a) {
  double n2 = 0;
  for (double v : a) n2 += v * v;
  return n2;
}

// Anderson mixing of a fixed-point iteration x = g(x) = x + f(x) over the last `depth` iterates:
// x_{k+1} = g_k − ΔG γ with γ = argmin ‖f_k − ΔF γ‖ (ΔF, ΔG the differences of successive f, g).
class AndersonMixing {
 public:
  explicit AndersonMixing(int depth) : depth_(depth) {}
  void clear() { dF_.clear(), dG_.clear(), f_prev_.clear(), g_prev_.clear(); }
  /// The next iterate from f_k and g_k = x_k + f_k.
  std::vector<double> next(const std::vector<double>& fk, const std::vector<double>& gk) {
    const std::size_t n = gk.size();
    if (!f_prev_.empty()) {
      std::vector<double> df(n), dg(n);
      for (std::size_t i = 0; i < n; ++i) df[i] = fk[i] - f_prev_[i], dg[i] = gk[i] - g_prev_[i];
      dF_.push_back(std::move(df)), dG_.push_back(std::move(dg));
      if (static_cast<int>(dF_.size()) > depth_) dF_.erase(dF_.begin()), dG_.erase(dG_.begin());
    }
    f_prev_ = fk, g_prev_ = gk;
    std::vector<double> x = gk;
    if (!dF_.empty()) {  // normal equations: no n × m copy
      const auto m = static_cast<Eigen::Index>(dF_.size());
      Eigen::MatrixXd G(m, m);
      Eigen::VectorXd h(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        h(a) = std::inner_product(dF_[a].begin(), dF_[a].end(), fk.begin(), 0.0);
        for (Eigen::Index b = 0; b <= a; ++b)
          G(a, b) = G(b, a) = std::inner_product(dF_[a].begin(), dF_[a].end(), dF_[b].begin(), 0.0);
      }
      const Eigen::VectorXd gamma = G.colPivHouseholderQr().solve(h);
      for (Eigen::Index c = 0; c < m; ++c)
        for (std::size_t i = 0; i < n; ++i) x[i] -= gamma(c) * dG_[c][i];
    }
    return x;
  }

 private:
  int depth_;
  std::vector<std::vector<double>> dF_, dG_;
  std::vector<double> f_prev_, g_prev_;
};

}  // namespace

FlowResult solve_flow(StokesSystem& system, const FlowProblem& problem, const FlowSolution& initial,
                      const PicardOptions& options) {
  FlowResult result;
  SolveTimes& times = result.times;
  system.reset_times();
  auto done = [&](FlowSolution u) {
    const double rank_rule = times.rank_rule;
    const int iterations = times.iterations;
    times = system.times();
    times.rank_rule = rank_rule, times.iterations = iterations;
    result.flow = std::move(u);
    return std::move(result);
  };
  if (problem.rings) {
    const auto t0 = std::chrono::steady_clock::now();
    drop_redundant_points(system.grid(), problem.bc, *problem.rings);
    times.rank_rule += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // the lubricated gaps, with η* of the first iterate (the previous step's flow) held for the step,
  // so that plain and frozen Picard iterate to the same fixed point (docs/decisions.md)
  auto lubricate = [&](std::span<const double> eta) {
    if (!problem.rings) return;
    problem.rings->lubrication.clear();
    if (!problem.lubrication.enabled) return;
    const auto t0 = std::chrono::steady_clock::now();
    problem.rings->lubrication =
        lubrication_links(system.grid(), problem.bc, *problem.rings, problem.lubrication.cutoff, eta);
    times.rank_rule += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const bool newtonian = rheology::is_newtonian(problem.fluid);
  const double tol2 = options.tol * options.tol;
  auto fail = [&] {
    return std::runtime_error(
        "Picard iteration did not converge in " + std::to_string(options.max_iter) +
        " iterations (solver.picard_max_iter) to solver.picard_tol = " + fmt::format("{:g}", options.tol));
  };
  FlowSolution u = initial;
  if (newtonian || !options.reuse) {  // plain Picard: a factorization per iteration
    for (int it = 1; it <= options.max_iter; ++it) {
      const auto eta = quadrature_viscosity(system.grid(), problem, u);
      if (it == 1) lubricate(eta);
      FlowSolution next = system.solve(eta, problem);
      times.iterations = it;
      if (newtonian) return done(std::move(next));
      const double d2 = velocity_change2(next.velocity, u.velocity);
      u = std::move(next);
      if (d2 <= tol2 * norm2(u.velocity)) return done(std::move(u));
    }
    throw fail();
  }
  // Reuse within the step: the factorization M of the first Picard matrix preconditions the
  // rest. Fixed point x = g(x) = x + M⁻¹(b − A(η(x)) x) (the Picard fixed point), accelerated by
  // Anderson mixing over the last few iterates; one solve with M per iteration instead of a
  // factorization. Stops, as plain Picard does, when the update M⁻¹r of the velocity is below
  // picard_tol relative; refactorizes at the current iterate if the mixing stalls. Measured on
  // bench-450-carreau: see bench/README.md. Nothing here outlives the step.
  constexpr int depth = 5, stall = 12;
  const int n_u = system.n_velocity_dofs();
  int it = 1;
  auto eta = quadrature_viscosity(system.grid(), problem, u);
  lubricate(eta);
  FlowSolution next = system.solve(eta, problem);
  times.iterations = it;
  {
    const double d2 = velocity_change2(next.velocity, u.velocity);
    u = std::move(next);
    if (d2 <= tol2 * norm2(u.velocity)) return done(std::move(u));
  }
  std::vector<double> x = system.last_solution();
  AndersonMixing mixing(depth);
  int since_factor = 0;
  while (++it <= options.max_iter) {
    times.iterations = it;
    eta = quadrature_viscosity(system.grid(), problem, u);
    if (since_factor >= stall) {  // the mixing stalls: a fresh factorization at this iterate
      u = system.solve(eta, problem);
      x = system.last_solution();
      mixing.clear();
      since_factor = 0;
      continue;
    }
    ++since_factor;
    const std::vector<double> fk = system.frozen_correction(eta, problem, x);
    std::vector<double> gk(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) gk[i] = x[i] + fk[i];
    const double d2 = norm2(std::span<const double>(fk).first(n_u));
    if (d2 <= tol2 * norm2(std::span<const double>(gk).first(n_u)))
      return done(system.extract(gk, problem.rings));
    x = mixing.next(fk, gk);
    u = system.extract(x, problem.rings);
  }
  throw fail();
}

}  // namespace moldfill::stokes
