// Pieces shared by our two MUMPS drivers (DirectSolver.cpp: one instance for the whole system;
// DomainSplitSolver.cpp: one instance per subdomain, each with a Schur complement). Internal to
// src/linalg.
#pragma once

#include <dmumps_c.h>

#include <memory>
#include <string>

namespace moldfill::linalg {
class DirectSolver;
}
namespace moldfill::linalg::detail {

/// The options every instance of ours uses, set after JOB = −1: no output streams, ICNTL(12) = 1,
/// ICNTL(14) = 60 and the developer knob MOLDFILL_MUMPS ("i8=8,c1=0.001" sets ICNTL(8), CNTL(1)).
void set_common_options(DMUMPS_STRUC_C& id);

/// "" when INFOG(1) ≥ 0, otherwise the message for a failed phase `what`.
std::string failure(int infog1, int infog2, const char* what);
inline std::string failure(const DMUMPS_STRUC_C& id, const char* what) {
  return failure(id.infog[0], id.infog[1], what);
}

/// The factorization workspace (MUMPS WK_USER) on transparent huge pages, kept across
/// factorizations; see the measurement in DirectSolver.cpp. provide() before every JOB = 2.
class MumpsWorkspace {
 public:
  void provide(DMUMPS_STRUC_C& id);

 private:
  struct FreeDeleter {
    void operator()(double* p) const;
  };
  std::unique_ptr<double, FreeDeleter> wk_;  // holds the factors between factorize() and solve()
  long long size_ = 0;
};

/// JOB = 2 with our workspace, relaxing ICNTL(14) and retrying on INFOG(1) = −8/−9 (workspace
/// too small: more delayed pivots than the analysis estimated).
void factorize_with_retries(DMUMPS_STRUC_C& id, MumpsWorkspace& wk);

/// DomainSplitSolver.cpp: systems below split_min_unknowns are solved by one instance.
std::unique_ptr<DirectSolver> make_domain_split_solver(int ordering, int split_min_unknowns);

}  // namespace moldfill::linalg::detail
