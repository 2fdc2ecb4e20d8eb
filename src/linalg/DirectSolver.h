// Sparse direct solvers for the symmetric indefinite saddle-point systems of the method.
// Backends: MUMPS (default: multifrontal LDLᵀ, SYM=2, AMD ordering) and UMFPACK (LU of the full
// matrix, to cross-check). Usage: analyze(A) once per pattern, factorize(A) per matrix, solve(b).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "linalg/SymmetricMatrix.h"

namespace moldfill::linalg {

struct SolverStats {
  int analyses = 0, factorizations = 0, solves = 0;
  double t_analysis = 0, t_factorization = 0, t_solve = 0;
  long delayed_pivots = 0;  // MUMPS INFOG(13), last factorization
  double factor_flops = 0;  // MUMPS RINFOG(3), last factorization
};

class DirectSolver {
 public:
  virtual ~DirectSolver() = default;
  /// Symbolic analysis of the pattern of A.
  virtual void analyze(const SymmetricMatrix& A) = 0;
  /// Numerical factorization of A (same pattern as the last analysis).
  virtual void factorize(const SymmetricMatrix& A) = 0;
  /// Solve A x = b with the last factorization; b is overwritten by x.
  virtual void solve(std::span<double> b) = 0;
  virtual std::string name() const = 0;
  const SolverStats& stats() const { return stats_; }

 protected:
  SolverStats stats_;
};

enum class Backend { mumps, umfpack };
std::unique_ptr<DirectSolver> make_solver(Backend backend);

/// Caps every thread pool we link (OpenBLAS) at n threads.
void set_thread_count(int n);

}  // namespace moldfill::linalg
