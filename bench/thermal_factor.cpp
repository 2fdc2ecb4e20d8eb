// Benchmark: the energy equation's implicit system (SIPG diffusion, M_c/Δt + a/Pe,
// src/thermal/EnergyOperator) on the bench-450 mesh with the thermal row's keys (melt up to x = 9):
// its assembly (the melt's blocks copied, against a mold of air where every block is computed),
// the operator's block-Jacobi conjugate gradients to several tolerances against the direct solution, and
// CHOLMOD's numeric factorization for several orderings and supernode settings, the variants interleaved
// round by round (the machine is shared: read the ratios). Not part of ctest.
//   build/thermal_factor [nx ny rounds]      LEVELS=1|2|3: supernode settings tried (default 3)
#include <cholmod.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "thermal/EnergyOperator.h"

using namespace moldfill;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// the lower triangle of A as a CHOLMOD matrix (stype −1); the arrays stay in the caller's vectors
struct Lower {
  std::vector<int> p, i;
  std::vector<double> x;
  cholmod_sparse s{};
  explicit Lower(const Eigen::SparseMatrix<double>& A) {
    const int n = static_cast<int>(A.cols());
    p.push_back(0);
    for (int c = 0; c < n; ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
        if (it.row() >= c) i.push_back(static_cast<int>(it.row())), x.push_back(it.value());
      p.push_back(static_cast<int>(i.size()));
    }
    s.nrow = s.ncol = n;
    s.nzmax = i.size();
    s.p = p.data(), s.i = i.data(), s.x = x.data();
    s.stype = -1, s.itype = CHOLMOD_INT, s.xtype = CHOLMOD_REAL, s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1, s.packed = 1;
  }
};

struct Variant {
  std::string name;
  std::function<void(cholmod_common&)> setup;
  bool element_order = false;  // order the element graph, each element's 4 dofs together
  cholmod_common cm{};
  cholmod_factor* L = nullptr;
  std::vector<double> times;
  double analysis = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const int nx = argc > 1 ? std::atoi(argv[1]) : 400, ny = argc > 2 ? std::atoi(argv[2]) : 40;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 7;
  const mesh::Grid grid(nx, ny, 10.0 * nx / 400, 1.0 * ny / 40);
  // bench-450 with the energy equation: melt up to x = 9 (Q1disc φ: 1 there, 0 beyond), the
  // thermal keys of make bench's thermal row, wetted walls θ = 0, the inlet and buffer θ = 1
  thermal::ThermalSpec spec;
  spec.peclet = 1000;
  std::vector<double> phi(4 * grid.n_elements(), 0.0);
  const double front = 0.9 * grid.length();
  for (int e = 0; e < grid.n_elements(); ++e)
    if (grid.element_center(e)[0] < front) std::fill(phi.begin() + 4 * e, phi.begin() + 4 * e + 4, 1.0);
  const thermal::Materials mat(grid, spec, phi, nullptr);
  const thermal::WallCondition wall = [&](mesh::Side side, double s) -> thermal::WallPoint {
    if (side == mesh::Side::left) return {thermal::WallPoint::dirichlet, 1.0};
    if (side == mesh::Side::right || s > front) return {};
    return {thermal::WallPoint::dirichlet, s < 1 ? 1.0 : 0.0};
  };
  // median time of `rounds` assemblies (no factorization)
  auto assembly_time = [&](thermal::EnergyOperator& o, const thermal::Materials& m) {
    std::vector<double> t;
    for (int r = 0; r < rounds; ++r) {
      const double t0 = now();
      o.assemble(m, wall, spec.peclet, 0.0025);
      t.push_back(now() - t0);
    }
    return median(t);
  };
  thermal::EnergyOperator op(grid);
  const double ta = assembly_time(op, mat);
  {  // the same with no melt (φ = 0: every block computed at its quadrature points)
    const std::vector<double> air(phi.size(), 0.0);
    const thermal::Materials mat_air(grid, spec, air, nullptr);
    thermal::EnergyOperator op_air(grid);
    std::printf(
        "assembly: median %.4f s (melt to x = %g: its blocks copied), %.4f s (no melt: all computed)\n", ta,
        front, assembly_time(op_air, mat_air));
  }
  Lower A(op.matrix());
  const int n = static_cast<int>(A.s.nrow);

  // the element graph's ordering (for element_order variants): METIS on the element adjacency
  std::vector<int> elem_perm;
  {
    cholmod_common c;
    cholmod_start(&c);
    const int ne = grid.n_elements();
    std::vector<int> p{0}, i;
    std::vector<double> x;
    for (int col = 0; col < ne; ++col) {
      const int r0 = 4 * col;
      for (int k = A.p[r0]; k < A.p[r0 + 1]; ++k)
        if (A.i[k] % 4 == 0 && A.i[k] / 4 >= col) i.push_back(A.i[k] / 4), x.push_back(1.0);
      p.push_back(static_cast<int>(i.size()));
    }
    cholmod_sparse E{};
    E.nrow = E.ncol = ne, E.nzmax = i.size(), E.p = p.data(), E.i = i.data(), E.x = x.data();
    E.stype = -1, E.itype = CHOLMOD_INT, E.xtype = CHOLMOD_PATTERN, E.dtype = CHOLMOD_DOUBLE, E.sorted = 1,
    E.packed = 1;
    std::vector<int> perm(ne);
    cholmod_metis(&E, nullptr, 0, 1, perm.data(), &c);
    for (int e : perm)
      for (int k = 0; k < 4; ++k) elem_perm.push_back(4 * e + k);
    cholmod_finish(&c);
  }

  // supernode amalgamation (CHOLMOD's nrelax / zrelax; 0: its defaults 4, 16, 48 / 0.8, 0.1, 0.05)
  auto relax = [](cholmod_common& c, int level) {
    if (level == 1)
      c.nrelax[0] = 16, c.nrelax[1] = 64, c.nrelax[2] = 192, c.zrelax[0] = 0.8, c.zrelax[1] = 0.2,
      c.zrelax[2] = 0.1;
    if (level == 2)
      c.nrelax[0] = 32, c.nrelax[1] = 128, c.nrelax[2] = 512, c.zrelax[0] = 0.9, c.zrelax[1] = 0.4,
      c.zrelax[2] = 0.2;
  };
  auto ordering = [](cholmod_common& c, int o) { c.nmethods = 1, c.method[0].ordering = o, c.postorder = 1; };
  std::vector<Variant> vs;
  const char* level_name[] = {"", ", relaxed 4x", ", relaxed 8x"};
  const int levels = std::getenv("LEVELS") ? std::atoi(std::getenv("LEVELS")) : 3;
  for (int level = 0; level < levels; ++level) {
    vs.push_back({std::string("METIS, supernodal") + level_name[level],
                  [=](cholmod_common& c) { ordering(c, CHOLMOD_METIS), relax(c, level); },
                  false,
                  {},
                  nullptr,
                  {},
                  0});
    vs.push_back({std::string("AMD, supernodal") + level_name[level],
                  [=](cholmod_common& c) { ordering(c, CHOLMOD_AMD), relax(c, level); },
                  false,
                  {},
                  nullptr,
                  {},
                  0});
    vs.push_back({std::string("element METIS, supernodal") + level_name[level],
                  [=](cholmod_common& c) { ordering(c, CHOLMOD_GIVEN), relax(c, level); },
                  true,
                  {},
                  nullptr,
                  {},
                  0});
  }
  if (levels == 3)
    vs.push_back({"NESDIS, supernodal",
                  [=](cholmod_common& c) { ordering(c, CHOLMOD_NESDIS); },
                  false,
                  {},
                  nullptr,
                  {},
                  0});
  if (levels == 3)
    vs.push_back({"METIS, simplicial",
                  [=](cholmod_common& c) { ordering(c, CHOLMOD_METIS), c.supernodal = CHOLMOD_SIMPLICIAL; },
                  false,
                  {},
                  nullptr,
                  {},
                  0});

  for (auto& v : vs) {
    cholmod_start(&v.cm);
    v.setup(v.cm);
    const double t0 = now();
    v.L = v.element_order ? cholmod_analyze_p(&A.s, elem_perm.data(), nullptr, 0, &v.cm)
                          : cholmod_analyze(&A.s, &v.cm);
    v.analysis = now() - t0;
  }
  std::vector<double> b(n, 1.0);
  for (int r = 0; r < rounds; ++r)
    for (auto& v : vs) {
      const double t0 = now();
      cholmod_factorize(&A.s, v.L, &v.cm);
      v.times.push_back(now() - t0);
      if (v.cm.status != CHOLMOD_OK) std::fprintf(stderr, "%s: status %d\n", v.name.c_str(), v.cm.status);
    }
  // conjugate gradients with the element blocks' inverses (block Jacobi), on b = M_c θ*/Δt + g with
  // θ* the initial θ (1 in the melt, 0 in the air)
  {
    const auto& M = op.matrix();
    std::vector<double> th(n), rhs(n);
    for (int k = 0; k < n; ++k) th[k] = phi[k];
    op.mass_times(th, rhs);
    for (int k = 0; k < n; ++k) rhs[k] = rhs[k] / 0.0025 + op.dirichlet_rhs()[k];
    const Eigen::Map<const Eigen::VectorXd> bv(rhs.data(), n);
    // the direct solution for the error
    cholmod_dense* B = cholmod_zeros(n, 1, CHOLMOD_REAL, &vs[0].cm);
    std::copy(rhs.begin(), rhs.end(), static_cast<double*>(B->x));
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, vs[0].L, B, &vs[0].cm);
    const Eigen::Map<const Eigen::VectorXd> xd(static_cast<double*>(X->x), n);
    for (double tol : {1e-10, 1e-12, 1e-14, 1e-15}) {  // the program's CG, from zero
      std::vector<double> ts;
      int it = 0;
      Eigen::VectorXd x;
      for (int r = 0; r < rounds; ++r) {
        const double t0 = now();
        x = Eigen::VectorXd::Zero(n);
        it = op.conjugate_gradients({x.data(), static_cast<std::size_t>(n)}, rhs, tol, 1000);
        ts.push_back(now() - t0);
      }
      std::printf(
          "block-Jacobi CG to %.0e: %d iterations, %.4f s, max |x - x_direct| %.2e, sum of residual %.2e\n",
          tol, it, median(ts), (x - xd).cwiseAbs().maxCoeff(), (bv - M * x).sum());
    }
    // conjugate gradients preconditioned by an incomplete Cholesky factorization (Eigen's
    // IncompleteCholesky: threshold-free IC with fill by the column counts, AMD ordering), timed
    // with the incomplete factorization, which would be done every step
    for (double tol : {1e-10, 1e-12, 1e-14}) {
      std::vector<double> ts, tf;
      int it = 0;
      Eigen::VectorXd x;
      for (int r = 0; r < rounds; ++r) {
        const double t0 = now();
        Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                                 Eigen::IncompleteCholesky<double>>
            cg;
        cg.setTolerance(tol);
        cg.setMaxIterations(1000);
        cg.compute(M);
        tf.push_back(now() - t0);
        x = cg.solve(bv);
        it = static_cast<int>(cg.iterations());
        ts.push_back(now() - t0);
      }
      std::printf(
          "IC-preconditioned CG to %.0e: %d iterations, %.4f s (of it the incomplete factorization %.4f s), "
          "max |x - x_direct| %.2e, sum of residual %.2e\n",
          tol, it, median(ts), median(tf), (x - xd).cwiseAbs().maxCoeff(), (bv - M * x).sum());
    }
    std::printf("direct: sum of residual %.2e, sum of b %.3e\n", (bv - M * xd).sum(), bv.sum());
    cholmod_free_dense(&X, &vs[0].cm), cholmod_free_dense(&B, &vs[0].cm);
  }
  std::printf("n = %d, nnz(lower) = %zu, %d rounds, load %s\n", n, A.i.size(), rounds,
              std::getenv("LOAD") ? std::getenv("LOAD") : "?");
  std::printf("%-40s %10s %12s %10s %10s\n", "variant", "analysis s", "flops", "nnz(L)", "factor s");
  const double ref = median(vs[0].times);
  for (auto& v : vs)
    std::printf("%-40s %10.3f %12.3g %10.3g %10.4f (%.2f)\n", v.name.c_str(), v.analysis, v.cm.fl, v.cm.lnz,
                median(v.times), median(v.times) / ref);
  for (auto& v : vs) cholmod_free_factor(&v.L, &v.cm), cholmod_finish(&v.cm);
}
