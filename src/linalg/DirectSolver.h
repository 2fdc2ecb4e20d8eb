// Sparse direct solvers for the symmetric indefinite saddle-point systems of the method.
// Backends: MUMPS (default: multifrontal LDLᵀ, SYM=2, AMD ordering) and UMFPACK (LU of the full
// matrix, to cross-check). Usage: analyze(A) once per pattern, factorize(A) per matrix, solve(b).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "linalg/SymmetricMatrix.h"

namespace moldfill::linalg {

struct SolverStats {
  int analyses = 0, factorizations = 0, solves = 0;
  double t_analysis = 0, t_factorization = 0, t_solve = 0;
  long delayed_pivots = 0;    // MUMPS INFOG(13), last factorization
  double factor_flops = 0;    // MUMPS RINFOG(3), last factorization
  long factor_memory_mb = 0;  // MUMPS INFOG(22), last factorization
};

/// A symmetric system as a fixed-pattern part plus extra entries (row, col, value) in either
/// triangle, e.g. the particle constraint rows whose pattern changes every step. Duplicates sum.
struct SystemView {
  const SymmetricMatrix* base = nullptr;
  int n = 0;  ///< total size, >= base->n()
  std::span<const int> extra_i, extra_j;
  std::span<const double> extra_v;
  std::int64_t nnz() const { return base->nnz() + static_cast<std::int64_t>(extra_i.size()); }
};
inline SystemView view(const SymmetricMatrix& A) { return {&A, A.n(), {}, {}, {}}; }

class DirectSolver {
 public:
  virtual ~DirectSolver() = default;
  /// Symbolic analysis of the pattern of A.
  virtual void analyze(const SystemView& A) = 0;
  /// Numerical factorization of A (same pattern as the last analysis).
  virtual void factorize(const SystemView& A) = 0;
  /// Solve A x = b with the last factorization; b is overwritten by x.
  virtual void solve(std::span<double> b) = 0;
  virtual std::string name() const = 0;
  /// A pivot order for the next analyses (order[k]: the dof eliminated k-th, a permutation of
  /// 0..n−1); empty: the backend's own ordering. Ignored by backends that order themselves.
  virtual void set_pivot_order(std::vector<int> order) { (void)order; }
  /// After set_pivot_order: its first n_first dofs and the next n_second form two subdomains that
  /// do not couple to each other, the rest is their interface (the top separator of a nested
  /// dissection). extra_interface: dofs of the subdomains to move to the interface (e.g. one mean
  /// pressure per subdomain: a subdomain enclosed by Dirichlet walls and the interface has a
  /// constant-pressure null space of its own). Used by the two-process solver; ignored by others.
  virtual void set_domain_split(int n_first, int n_second, std::vector<int> extra_interface) {
    (void)n_first, (void)n_second, (void)extra_interface;
  }
  const SolverStats& stats() const { return stats_; }

 protected:
  SolverStats stats_;
};

enum class Backend { mumps, umfpack };

/// How the solvers, and the stages around them, may use the machine.
struct Parallelism {
  /// The cores: n ≥ 2 gives MUMPS solvers made meanwhile two processes of one OpenBLAS thread each
  /// (measured faster than one process with two OpenBLAS threads, bench/README.md); n = 1 one
  /// process, one thread. Other stages may use as many threads.
  int threads = 1;
  /// Systems smaller than this many unknowns are solved by one process even with two (< 0: the
  /// default, 8 000, measured in bench/README.md lever (i), or the developer knob
  /// MOLDFILL_SPLIT_MIN; tests lower it to split small meshes).
  int split_min_unknowns = -1;
};

/// The parallelism in force: that of the innermost live ScopedParallelism (one thread and the
/// default split threshold without one).
const Parallelism& parallelism();
/// parallelism().threads
int thread_count();

/// Sets the parallelism while it lives (for the solvers made and the stages run meanwhile) and
/// restores the one before when it ends. Make and end it on the thread that runs the solvers.
class ScopedParallelism {
 public:
  explicit ScopedParallelism(Parallelism p);
  ~ScopedParallelism();
  ScopedParallelism(const ScopedParallelism&) = delete;
  ScopedParallelism& operator=(const ScopedParallelism&) = delete;

 private:
  Parallelism previous_;
};

/// @param[in] mumps_ordering  MUMPS ICNTL(7) (0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 6 QAMD); −1: ours (AMD)
/// @param[in] processes       1: one MUMPS instance; 2: the two-subdomain solver (a worker process
///                            factorizes the second subdomain; DomainSplitSolver.cpp); 0: as the
///                            parallelism in force. The split threshold is the one in force.
std::unique_ptr<DirectSolver> make_solver(Backend backend, int mumps_ordering = -1, int processes = 0);

/// Peak resident memory of the worker processes of the two-subdomain solvers alive now, without
/// the pages they inherited from us at fork and without their shared mapping with us (the second
/// subdomain's matrix: in our resident memory already) (bytes; 0 without workers).
std::int64_t solver_workers_peak_memory_bytes();

}  // namespace moldfill::linalg
