#include "linalg/DirectSolver.h"

#include <dmumps_c.h>

#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "linalg/mumps_common.h"

extern "C" void openblas_set_num_threads(int);

namespace moldfill::linalg {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// MUMPS, sequential, symmetric indefinite (SYM=2). Measured on the 400 × 40 paper system: the
// default analysis (ICNTL(12)=0 picks a compressed ordering with maximum matching) takes ~10 s,
// the plain AMD ordering (ICNTL(7)=0, ICNTL(12)=1) 0.14 s with a similar factorization time.
class MumpsSolver final : public DirectSolver {
 public:
  explicit MumpsSolver(int ordering) {
    id_.comm_fortran = -987654;  // USE_COMM_WORLD of the sequential MPI stub
    id_.par = 1;
    id_.sym = 2;
    id_.job = -1;
    dmumps_c(&id_);
    check("initialization");
    detail::set_common_options(id_);
    ordering_ = ordering >= 0 ? ordering : 6;
    icntl(7) = ordering_;  // QAMD by default: AMD quality, 3-5x faster analysis here
  }
  ~MumpsSolver() override {
    id_.job = -2;
    dmumps_c(&id_);
  }
  std::string name() const override { return "mumps"; }

  void set_pivot_order(std::vector<int> order) override { order_ = std::move(order); }
  void analyze(const SystemView& A) override {
    const double t0 = now();
    load_pattern(A);
    if (!order_.empty()) {
      if (static_cast<int>(order_.size()) != A.n)
        throw std::logic_error("mumps: a pivot order of " + std::to_string(order_.size()) +
                               " dofs for a system of " + std::to_string(A.n));
      perm_.assign(A.n, 0);
      for (int k = 0; k < A.n; ++k) perm_[order_[k]] = k + 1;  // PERM_IN(i): position of variable i
      id_.perm_in = perm_.data();
      icntl(7) = 1;
    } else {
      id_.perm_in = nullptr;
      icntl(7) = ordering_;
    }
    id_.job = 1;
    dmumps_c(&id_);
    check("analysis");
    stats_.t_analysis += now() - t0;
    ++stats_.analyses;
  }
  void factorize(const SystemView& A) override {
    const double t0 = now();
    if (A.n != id_.n || static_cast<std::size_t>(A.nnz()) != irn_.size())
      throw std::logic_error(
          "mumps: factorize with a pattern that was not analysed (n = " + std::to_string(A.n) + ", " +
          std::to_string(A.nnz()) + " entries; analysed n = " + std::to_string(id_.n) + ", " +
          std::to_string(irn_.size()) + " entries)");
    load_values(A);
    detail::factorize_with_retries(id_, workspace_);
    check("factorization");
    stats_.delayed_pivots = id_.infog[12];
    stats_.factor_flops = id_.rinfog[2];
    stats_.factor_memory_mb = id_.infog[21];
    stats_.t_factorization += now() - t0;
    ++stats_.factorizations;
  }
  void solve(std::span<double> b) override {
    const double t0 = now();
    if (static_cast<int>(b.size()) != id_.n)
      throw std::logic_error("mumps: a right-hand side of " + std::to_string(b.size()) +
                             " entries for a system of " + std::to_string(id_.n));
    id_.nrhs = 1;
    id_.lrhs = id_.n;
    id_.rhs = b.data();
    id_.job = 3;
    dmumps_c(&id_);
    check("solve");
    stats_.t_solve += now() - t0;
    ++stats_.solves;
  }

 private:
  MUMPS_INT& icntl(int k) { return id_.icntl[k - 1]; }
  // The main workspace of the factorization (fronts and factors) is ours (MUMPS WK_USER), kept
  // across factorizations and backed by transparent huge pages (madvise; this machine's THP mode
  // is "madvise", so nothing else gets them). Measured on bench-450, the cores otherwise idle,
  // 2 rounds: factorization 0.641/0.699 s with MUMPS's own workspace, 0.638/0.685 s with ours on
  // 4 kB pages, 0.343/0.360 s on huge pages (step 0.87–0.96 → 0.59–0.63 s), peak RSS 387 → 390
  // MB: the multifrontal assembly and the dense kernels of this system are bound by TLB misses
  // on the workspace (detail::MumpsWorkspace, mumps_common.cpp).
  void load_pattern(const SystemView& A) {
    const auto rp = A.base->row_ptr();
    const auto cols = A.base->cols();
    const std::size_t nb = cols.size(), ne = A.extra_i.size();
    irn_.resize(nb + ne);
    jcn_.resize(nb + ne);
    for (int i = 0; i < A.base->n(); ++i)
      for (int k = rp[i]; k < rp[i + 1]; ++k) {
        irn_[k] = i + 1;
        jcn_[k] = cols[k] + 1;
      }
    for (std::size_t k = 0; k < ne; ++k) {
      irn_[nb + k] = A.extra_i[k] + 1;
      jcn_[nb + k] = A.extra_j[k] + 1;
    }
    id_.n = A.n;
    id_.nnz = static_cast<MUMPS_INT8>(nb + ne);
    id_.irn = irn_.data();
    id_.jcn = jcn_.data();
    load_values(A);
  }
  void load_values(const SystemView& A) {
    const auto v = A.base->values();
    a_.resize(v.size() + A.extra_v.size());
    std::copy(v.begin(), v.end(), a_.begin());
    std::copy(A.extra_v.begin(), A.extra_v.end(), a_.begin() + static_cast<std::ptrdiff_t>(v.size()));
    id_.a = a_.data();
  }
  void check(const char* what) const {
    if (const std::string msg = detail::failure(id_, what); !msg.empty()) throw std::runtime_error(msg);
  }
  DMUMPS_STRUC_C id_{};
  int ordering_ = 6;
  std::vector<int> order_;
  std::vector<MUMPS_INT> irn_, jcn_, perm_;
  std::vector<double> a_;
  detail::MumpsWorkspace workspace_;
};

// UMFPACK through Eigen on the full (both triangles) matrix: an independent LU to cross-check.
class UmfpackSolver final : public DirectSolver {
 public:
  std::string name() const override { return "umfpack"; }
  void analyze(const SystemView& A) override {
    const double t0 = now();
    build_full(A);
    lu_.analyzePattern(full_);
    if (lu_.info() != Eigen::Success) throw std::runtime_error("UMFPACK analysis failed");
    stats_.t_analysis += now() - t0;
    ++stats_.analyses;
  }
  void factorize(const SystemView& A) override {
    const double t0 = now();
    build_full(A);
    lu_.factorize(full_);
    if (lu_.info() != Eigen::Success)
      throw std::runtime_error("UMFPACK factorization failed (singular matrix?)");
    stats_.t_factorization += now() - t0;
    ++stats_.factorizations;
  }
  void solve(std::span<double> b) override {
    const double t0 = now();
    if (static_cast<Eigen::Index>(b.size()) != full_.rows())
      throw std::logic_error("umfpack: a right-hand side of " + std::to_string(b.size()) +
                             " entries for a system of " + std::to_string(full_.rows()));
    Eigen::Map<Eigen::VectorXd> bb(b.data(), static_cast<Eigen::Index>(b.size()));
    Eigen::VectorXd x = lu_.solve(bb);
    bb = x;
    stats_.t_solve += now() - t0;
    ++stats_.solves;
  }

 private:
  void build_full(const SystemView& A) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(2 * A.nnz());
    const auto rp = A.base->row_ptr();
    const auto cols = A.base->cols();
    const auto vals = A.base->values();
    for (int i = 0; i < A.base->n(); ++i)
      for (int k = rp[i]; k < rp[i + 1]; ++k) {
        t.emplace_back(i, cols[k], vals[k]);
        if (cols[k] != i) t.emplace_back(cols[k], i, vals[k]);
      }
    for (std::size_t k = 0; k < A.extra_i.size(); ++k) {
      t.emplace_back(A.extra_i[k], A.extra_j[k], A.extra_v[k]);
      if (A.extra_i[k] != A.extra_j[k]) t.emplace_back(A.extra_j[k], A.extra_i[k], A.extra_v[k]);
    }
    full_.resize(A.n, A.n);
    full_.setFromTriplets(t.begin(), t.end());
  }
  Eigen::SparseMatrix<double> full_;
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu_;
};

}  // namespace

namespace {
Parallelism in_force;  // changed only by ScopedParallelism

// Below this many unknowns one process is faster (bench/README.md lever (i): 50 × 5 elements,
// n ≈ 3 200: 0.0073 s/step with one process, 0.0081 s with two; 100 × 10, n ≈ 12 000: 0.028 vs
// 0.020 s). MOLDFILL_SPLIT_MIN: developer knob for bench/ (the threshold's measurement).
int split_min_unknowns(const Parallelism& p) {
  if (p.split_min_unknowns >= 0) return p.split_min_unknowns;
  const char* e = std::getenv("MOLDFILL_SPLIT_MIN");
  return e ? std::atoi(e) : 8000;
}
}  // namespace

const Parallelism& parallelism() { return in_force; }
int thread_count() { return in_force.threads; }

ScopedParallelism::ScopedParallelism(Parallelism p) : previous_(in_force) {
  p.threads = std::max(1, p.threads);
  in_force = p;
  openblas_set_num_threads(1);
}
ScopedParallelism::~ScopedParallelism() { in_force = previous_; }

std::unique_ptr<DirectSolver> make_solver(Backend backend, int mumps_ordering, int processes) {
  if (backend == Backend::umfpack) return std::make_unique<UmfpackSolver>();
  if ((processes > 0 ? processes : in_force.threads) >= 2)
    return detail::make_domain_split_solver(mumps_ordering, split_min_unknowns(in_force));
  return std::make_unique<MumpsSolver>(mumps_ordering);
}

}  // namespace moldfill::linalg
