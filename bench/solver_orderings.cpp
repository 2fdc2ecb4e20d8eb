// Benchmark: analysis / factorization / solve of the paper-size augmented Stokes system for each
// MUMPS ordering (and UMFPACK), fluid-only and with 450 particles. Not part of ctest.
//   build/solver_orderings [nx ny n_particles [ordering [0|1]]]
// BENCH_DUMP=prefix (opt-in): the "ND, with particles" system is also written to prefix.bin for
// bench/mumps_mpi.c (format in dump_system below), then the benchmark continues as before.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "concentration/concentration.h"
#include "particles/placement.h"
#include "stokes/StokesSystem.h"

using namespace moldfill;

namespace {

// The system of the last sys.solve() (with the rings rr) as prefix.bin, native byte order:
//   char magic[8] = "MFDUMP1", int32 n, int64 nnz,
//   int32 irn[nnz], int32 jcn[nnz], double a[nnz]   (1-based, upper triangle irn <= jcn,
//                                                     duplicates to be summed, as given to MUMPS)
//   double rhs[n], int32 perm_in[n]                  (MUMPS PERM_IN of our nested dissection:
//                                                     perm_in[i] = 1-based pivot position of i)
//   double x[n]                                      (the sequential program's solution)
void dump_system(const stokes::StokesSystem& sys, const stokes::RigidRings& rr, const std::string& prefix) {
  const linalg::SystemView view = sys.assembled();
  const linalg::SymmetricMatrix& A = *view.base;
  const auto xi = view.extra_i, xj = view.extra_j;
  const auto xv = view.extra_v;
  const std::vector<double>& rhs = sys.assembled_rhs();
  const std::int32_t n = view.n;
  const std::vector<int> order = sys.pivot_order(&rr);
  const std::vector<double>& x = sys.last_solution();
  if (static_cast<int>(order.size()) != n || static_cast<int>(rhs.size()) != n ||
      static_cast<int>(x.size()) != n)
    throw std::logic_error("dump_system: inconsistent sizes");
  const std::int64_t nnz = A.nnz() + static_cast<std::int64_t>(xi.size());
  std::vector<std::int32_t> irn(nnz), jcn(nnz), perm(n);
  std::vector<double> a(nnz);
  const auto rp = A.row_ptr();
  const auto cols = A.cols();
  const auto vals = A.values();
  std::int64_t k = 0;
  for (int i = 0; i < A.n(); ++i)
    for (int p = rp[i]; p < rp[i + 1]; ++p, ++k)
      irn[k] = std::min(i, cols[p]) + 1, jcn[k] = std::max(i, cols[p]) + 1, a[k] = vals[p];
  for (std::size_t p = 0; p < xi.size(); ++p, ++k)
    irn[k] = std::min(xi[p], xj[p]) + 1, jcn[k] = std::max(xi[p], xj[p]) + 1, a[k] = xv[p];
  for (int q = 0; q < n; ++q) perm[order[q]] = q + 1;
  const std::string path = prefix + ".bin";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("dump_system: cannot open " + path);
  const char magic[8] = "MFDUMP1";
  bool ok = std::fwrite(magic, 1, 8, f) == 8 && std::fwrite(&n, sizeof n, 1, f) == 1 &&
            std::fwrite(&nnz, sizeof nnz, 1, f) == 1;
  ok = ok && std::fwrite(irn.data(), sizeof(std::int32_t), nnz, f) == static_cast<std::size_t>(nnz);
  ok = ok && std::fwrite(jcn.data(), sizeof(std::int32_t), nnz, f) == static_cast<std::size_t>(nnz);
  ok = ok && std::fwrite(a.data(), sizeof(double), nnz, f) == static_cast<std::size_t>(nnz);
  ok = ok && std::fwrite(rhs.data(), sizeof(double), n, f) == static_cast<std::size_t>(n);
  ok = ok && std::fwrite(perm.data(), sizeof(std::int32_t), n, f) == static_cast<std::size_t>(n);
  ok = ok && std::fwrite(x.data(), sizeof(double), n, f) == static_cast<std::size_t>(n);
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) throw std::runtime_error("dump_system: write error on " + path);
  std::printf("dumped n = %d, nnz = %lld to %s\n", n, static_cast<long long>(nnz), path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const int nx = argc > 1 ? std::atoi(argv[1]) : 400, ny = argc > 2 ? std::atoi(argv[2]) : 40;
  const int n_part = argc > 3 ? std::atoi(argv[3]) : 450;
  const linalg::ScopedParallelism parallelism(
      {std::getenv("BENCH_THREADS") ? std::atoi(std::getenv("BENCH_THREADS")) : 2});
  const mesh::Grid g(nx, ny, 10.0, 1.0);
  stokes::Boundaries b;
  b.left.segments = {{-1e300, 1e300, stokes::BcType::velocity, {1, 0}}};
  b.right.segments = {{-1e300, 1e300, stokes::BcType::traction_free, {0, 0}}};
  b.bottom.segments = {{-1e300, 1.0, stokes::BcType::velocity, {1, 0}},
                       {1.0, 1e300, stokes::BcType::wetting, {0, 0}}};
  b.top = b.bottom;
  std::vector<char> wetted(g.n_q2_nodes(), 0);
  for (int I = 0; I < g.n_q2_cols(); ++I)
    if (I * 0.5 * g.hx() < 9.0) wetted[g.q2_node(I, 0)] = wetted[g.q2_node(I, 2 * ny)] = 1;
  const auto bc = stokes::make_constraints(g, b, stokes::DryWalls::traction_free, wetted);
  const auto phi = concentration::project_initial_fill(g, 9.0);
  const auto eta = stokes::quadrature_viscosity(g, {.fluid = rheology::Newtonian{1.0}, .phi = phi}, {});
  const double R = 0.025;
  const particles::Circle shape{R};
  std::mt19937_64 gen(1);
  const auto centres = particles::place_random(n_part, {{1 + R, 9 - R}, {R + 0.005, 1 - R - 0.005}}, shape,
                                               0.005, 0, gen, "bench");
  stokes::RigidRings rr;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    stokes::Ring r;
    r.first_point = static_cast<int>(rr.points.size());
    r.n_points = 16;
    r.shape = shape;
    rr.rings.push_back(r);
    for (int k = 0; k < 16; ++k) {
      const auto off = shape.boundary_point(16, k);
      stokes::RingPoint p;
      p.rx = off[0], p.ry = off[1];
      p.x = centres[i][0] + p.rx, p.y = centres[i][1] + p.ry;
      p.particle = static_cast<int>(i);
      rr.points.push_back(p);
    }
  }
  stokes::drop_redundant_points(g, bc, rr);
  std::printf("grid %d x %d, %d particles (%d points dropped)\n", nx, ny, n_part, rr.dropped_points);
  std::printf("%-10s %10s %10s %10s %10s %10s %12s %8s\n", "ordering", "assembly", "analysis", "factor",
              "solve", "GFlop", "delayed", "MB");
  struct Variant {
    const char* name;
    linalg::Backend b;
    int ord;
  };
  for (const Variant v :
       {Variant{"AMD", linalg::Backend::mumps, 0}, Variant{"AMF", linalg::Backend::mumps, 2},
        Variant{"SCOTCH", linalg::Backend::mumps, 3}, Variant{"PORD", linalg::Backend::mumps, 4},
        Variant{"QAMD", linalg::Backend::mumps, 6}, Variant{"ND", linalg::Backend::mumps, -1},
        Variant{"UMFPACK", linalg::Backend::umfpack, -1}}) {
    if (argc > 4 && std::string(argv[4]) != v.name) continue;
    for (bool with_p : {false, true}) {
      if (argc > 5 && with_p != (std::atoi(argv[5]) != 0)) continue;
      if (with_p && n_part == 0) continue;
      stokes::StokesSystem sys(g, v.b, v.ord);
      auto rings = rr;
      const stokes::FlowProblem problem{.bc = bc, .rings = with_p ? &rings : nullptr};
      try {
        sys.solve(eta, problem);
        const stokes::SolveTimes t = sys.times();
        sys.reset_times();  // second solve: analysis reused when the pattern is fixed
        rings = rr;
        sys.solve(eta, problem);
        const stokes::SolveTimes t2 = sys.times();
        const auto& st = sys.solver().stats();
        if (const char* dump = std::getenv("BENCH_DUMP");
            dump && *dump && with_p && v.ord == -1 && v.b == linalg::Backend::mumps)
          dump_system(sys, rings, dump);
        std::printf("%-10s %10.3f %10.3f %10.3f %10.3f %10.2f %12ld %8ld  %s\n", v.name, t2.assembly,
                    t.analysis, t2.factorization, t2.solve, st.factor_flops / 1e9, st.delayed_pivots,
                    st.factor_memory_mb, with_p ? "particles" : "fluid only");
      } catch (const std::exception& e) {
        std::printf("%-10s failed: %s\n", v.name, e.what());
      }
      std::fflush(stdout);
    }
  }
}
