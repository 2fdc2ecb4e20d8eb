// Two-subdomain direct solver on the two cores: the system is split at the top separator of our
// nested-dissection order (set_domain_split) into two subdomains I₁, I₂ that do not couple to each
// other and the interface Γ (the separator and the zero-diagonal dofs ordered with it). Each
// subdomain [I_s, Γ] is factorized by its own sequential MUMPS instance with Γ as its Schur
// complement (ICNTL(19)), one in this process and one in a forked worker process, at the same
// time; the interface system S = S₁ + S₂ (a few hundred unknowns) is dense and solved here.
// Solve: both reduce their right-hand sides onto Γ (ICNTL(26) = 1), we solve S x_Γ = g, both
// expand (ICNTL(26) = 2).
//
// Why a process and not a thread: the sequential MUMPS keeps factorization state in Fortran
// module variables (its load-balancing module is initialised by every factorization), so two
// instances must not run in one address space at the same time. The worker is forked once
// (detail::WorkerProcess, WorkerProcess.cpp: the fork, socket and shared-memory plumbing and the
// worker's failures), shares a memfd mapping with us for its matrix, right-hand side and Schur
// complement, and takes one-byte commands.
//
// Measured (bench/README.md, lever (i)): MUMPS's own parallel version on 2 MPI ranks gains only
// 1.1× on this system once the workspace is on huge pages; this split gains more because the two
// halves of the tree are independent and the interface is tiny (≈ 200 dofs).
#include <dmumps_c.h>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "linalg/DirectSolver.h"
#include "linalg/WorkerProcess.h"
#include "linalg/mumps_common.h"

extern "C" void openblas_set_num_threads(int);

namespace moldfill::linalg {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One subdomain: n local unknowns, the last ng of them the interface (its Schur complement). The
// local numbering follows our pivot order, so the pivot order given to MUMPS is the identity.
class SchurDomain {
 public:
  SchurDomain() {
    id_.comm_fortran = -987654;  // USE_COMM_WORLD of the sequential MPI stub
    id_.par = 1;
    id_.sym = 2;
    id_.job = -1;
    dmumps_c(&id_);
    detail::set_common_options(id_);
    id_.icntl[6] = 1;   // ICNTL(7): our order (PERM_IN)
    id_.icntl[18] = 1;  // ICNTL(19): Schur complement, centralized, returned in SCHUR
  }
  ~SchurDomain() {
    id_.job = -2;
    dmumps_c(&id_);
  }
  SchurDomain(const SchurDomain&) = delete;
  SchurDomain& operator=(const SchurDomain&) = delete;

  /// irn, jcn (1-based, one triangle) and a must stay valid until the next analyze.
  int analyze(int n, int ng, std::int64_t nnz, int* irn, int* jcn, double* a) {
    perm_.resize(n);
    for (int i = 0; i < n; ++i) perm_[i] = i + 1;
    listvar_.resize(ng);
    for (int g = 0; g < ng; ++g) listvar_[g] = n - ng + g + 1;
    id_.n = n;
    id_.nnz = nnz;
    id_.irn = irn;
    id_.jcn = jcn;
    id_.a = a;
    id_.perm_in = perm_.data();
    id_.size_schur = ng;
    id_.listvar_schur = listvar_.data();
    id_.job = 1;
    dmumps_c(&id_);
    return id_.infog[0];
  }
  /// schur: ng × ng, filled with the Schur complement (one triangle or both; see symmetrize()).
  int factorize(double* a, double* schur) {
    id_.a = a;
    id_.schur = schur;
    std::fill(schur, schur + static_cast<std::size_t>(id_.size_schur) * id_.size_schur, 0.0);
    detail::factorize_with_retries(id_, workspace_);
    return id_.infog[0];
  }
  /// phase 1: rhs (n) → reduced right-hand side red (ng); phase 2: red holds x_Γ, rhs → solution.
  int solve(int phase, double* rhs, double* red) {
    id_.nrhs = 1;
    id_.lrhs = id_.n;
    id_.rhs = rhs;
    id_.redrhs = red;
    id_.lredrhs = id_.size_schur;
    id_.icntl[25] = phase;  // ICNTL(26)
    id_.job = 3;
    dmumps_c(&id_);
    id_.icntl[25] = 0;
    return id_.infog[0];
  }
  const DMUMPS_STRUC_C& id() const { return id_; }

 private:
  DMUMPS_STRUC_C id_{};
  std::vector<MUMPS_INT> perm_, listvar_;
  detail::MumpsWorkspace workspace_;
};

// What the worker process reads and writes, at the start of the shared mapping.
struct Shared {
  std::int32_t n, ng;
  std::int64_t nnz;
  std::uint64_t off_irn, off_jcn, off_a, off_rhs, off_red, off_schur;
  std::int32_t infog1, infog2, delayed, memory_mb;
  double flops;
};

enum Command : char { kAnalyze = 'a', kFactorize = 'f', kReduce = 'r', kExpand = 'e' };

template <class T>
T* at(void* base, std::uint64_t off) {
  return reinterpret_cast<T*>(static_cast<char*>(base) + off);
}

// Developer knob for the tests (MOLDFILL_WORKER_FAULT, read in the worker): "bad_alloc" or
// "throw" makes the worker fail at its first factorization, as an allocation of its workspace could.
void injected_fault(char command) {
  static const char* fault = std::getenv("MOLDFILL_WORKER_FAULT");
  if (!fault || command != kFactorize) return;
  if (std::strcmp(fault, "bad_alloc") == 0) throw std::bad_alloc();
  if (std::strcmp(fault, "throw") == 0) throw std::runtime_error("failure injected by MOLDFILL_WORKER_FAULT");
}

// The second subdomain's side, run in the worker: its own MUMPS instance, the commands on the data
// in the shared mapping (a Shared header, then the arrays at its offsets).
detail::WorkerProcess::Handler second_subdomain() {
  openblas_set_num_threads(1);
  auto dom = std::make_shared<SchurDomain>();
  return [dom](char c, void* base) {
    injected_fault(c);
    auto* h = static_cast<Shared*>(base);
    int info = 0;
    if (c == kAnalyze)
      info = dom->analyze(h->n, h->ng, h->nnz, at<int>(base, h->off_irn), at<int>(base, h->off_jcn),
                          at<double>(base, h->off_a));
    else if (c == kFactorize)
      info = dom->factorize(at<double>(base, h->off_a), at<double>(base, h->off_schur));
    else if (c == kReduce || c == kExpand)
      info = dom->solve(c == kReduce ? 1 : 2, at<double>(base, h->off_rhs), at<double>(base, h->off_red));
    else
      throw std::logic_error(std::string("unknown command '") + c + "'");
    h->infog1 = info;
    h->infog2 = dom->id().infog[1];
    h->delayed = dom->id().infog[12];
    h->flops = dom->id().rinfog[2];
    h->memory_mb = dom->id().infog[21];
  };
}

// ng × ng from MUMPS (SYM = 2, ICNTL(19) = 1): the lower triangle by rows, i.e. the upper
// triangle of our column-major array; the other triangle holds work values (measured: entries up
// to 0.3 beside 176). Mirrors the valid triangle.
void symmetrize(double* s, int ng) {
  for (int j = 0; j < ng; ++j)
    for (int i = j + 1; i < ng; ++i)
      s[static_cast<std::size_t>(j) * ng + i] = s[static_cast<std::size_t>(i) * ng + j];
}

class DomainSplitSolver final : public DirectSolver {
 public:
  DomainSplitSolver(int ordering, int split_min_unknowns)
      : ordering_(ordering), split_min_unknowns_(split_min_unknowns) {}
  std::string name() const override { return "mumps-split"; }

  void set_pivot_order(std::vector<int> order) override {
    order_ = std::move(order);
    n1_ = n2_ = 0;
    extra_.clear();
  }
  void set_domain_split(int n_first, int n_second, std::vector<int> extra_interface) override {
    n1_ = n_first, n2_ = n_second, extra_ = std::move(extra_interface);
  }

  void analyze(const SystemView& A) override {
    const double t0 = now();
    split_ = plan(A);
    if (!split_) {
      if (!single_) single_ = make_solver(Backend::mumps, ordering_, 1);
      single_->set_pivot_order(order_);
      single_->analyze(A);
      stats_.t_analysis += now() - t0;
      ++stats_.analyses;
      return;
    }
    if (!worker_) worker_ = std::make_unique<detail::WorkerProcess>(second_subdomain);
    const std::size_t nnz1 = n_entries_[1];
    Shared offsets{};
    const std::size_t need = layout(nnz1, offsets);
    void* base = worker_->reserve(need);
    auto* h = header();
    *h = offsets;
    h->n = n_local_[1], h->ng = ng_, h->nnz = static_cast<std::int64_t>(nnz1);
    // fill the pattern of both subdomains
    irn0_.resize(n_entries_[0]), jcn0_.resize(n_entries_[0]), a0_.resize(n_entries_[0]);
    int* irn1 = at<int>(base, h->off_irn);
    int* jcn1 = at<int>(base, h->off_jcn);
    double* a1 = at<double>(base, h->off_a);
    std::size_t k0 = 0, k1 = 0;
    for_each_entry(A, [&](int i, int j, double v) {  // pattern and values in one pass
      const int s = sub_of(i, j);
      const int li = local(i, s) + 1, lj = local(j, s) + 1;
      if (s == 0)
        irn0_[k0] = li, jcn0_[k0] = lj, a0_[k0++] = v;
      else
        irn1[k1] = li, jcn1[k1] = lj, a1[k1++] = v;
    });
    worker_->send(kAnalyze);
    const int info0 = dom0_.analyze(n_local_[0], ng_, static_cast<std::int64_t>(k0), irn0_.data(),
                                    jcn0_.data(), a0_.data());
    worker_->wait();
    check(info0, dom0_.id().infog[1], "analysis (subdomain 1)");
    check(h->infog1, h->infog2, "analysis (subdomain 2)");
    stats_.t_analysis += now() - t0;
    ++stats_.analyses;
  }

  void factorize(const SystemView& A) override {
    const double t0 = now();
    if (!split_) {
      single_->factorize(A);
      stats_.t_factorization += now() - t0;
      ++stats_.factorizations;
      const auto& s = single_->stats();
      stats_.delayed_pivots = s.delayed_pivots, stats_.factor_flops = s.factor_flops;
      stats_.factor_memory_mb = s.factor_memory_mb;
      return;
    }
    if (A.nnz() != static_cast<std::int64_t>(n_entries_[0] + n_entries_[1]))
      throw std::logic_error("mumps-split: factorize with a pattern that was not analysed (" +
                             std::to_string(A.nnz()) + " entries, analysed " +
                             std::to_string(n_entries_[0] + n_entries_[1]) + ")");
    scatter_values(A);
    auto* h = header();
    worker_->send(kFactorize);
    schur0_.resize(static_cast<std::size_t>(ng_) * ng_);
    const int info0 = dom0_.factorize(a0_.data(), schur0_.data());
    worker_->wait();
    check(info0, dom0_.id().infog[1], "factorization (subdomain 1)");
    check(h->infog1, h->infog2, "factorization (subdomain 2)");
    double* s1 = at<double>(worker_->shared(), h->off_schur);
    symmetrize(schur0_.data(), ng_);
    symmetrize(s1, ng_);
    Eigen::Map<Eigen::MatrixXd> S0(schur0_.data(), ng_, ng_), S1(s1, ng_, ng_);
    const Eigen::MatrixXd S = S0 + S1;
    interface_.compute(S);
    interface_scale_.resize(0);
    double rcond = interface_.rcond();
    if (!(rcond > 1e-15)) {
      // Badly scaled rather than singular, where viscosities differ by many orders (a frozen skin
      // at ×1e4 next to the air at 1e-3: the interface rows' sizes span ~1e9 and the unscaled rcond
      // estimate falls below 1e-15): equilibrate, D S D with D = 1/sqrt(the largest |S_ij| of row
      // i), and decide on that. Only then, so that every system that passed before is solved as
      // before, bit for bit.
      interface_scale_ = S.cwiseAbs().rowwise().maxCoeff().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
      interface_.compute(interface_scale_.asDiagonal() * S * interface_scale_.asDiagonal());
      rcond = interface_.rcond();
    }
    if (!(rcond > 1e-15))
      throw std::runtime_error("MUMPS factorization failed: the interface system is singular (rcond " +
                               fmt::format("{:.3g}", rcond) + ", equilibrated)");
    stats_.delayed_pivots = dom0_.id().infog[12] + h->delayed;
    stats_.factor_flops = dom0_.id().rinfog[2] + h->flops;
    stats_.factor_memory_mb = dom0_.id().infog[21] + h->memory_mb;
    stats_.t_factorization += now() - t0;
    ++stats_.factorizations;
  }

  void solve(std::span<double> b) override {
    const double t0 = now();
    if (!split_) {
      single_->solve(b);
      stats_.t_solve += now() - t0;
      ++stats_.solves;
      return;
    }
    if (static_cast<int>(b.size()) != n_)
      throw std::logic_error("mumps-split: a right-hand side of " + std::to_string(b.size()) +
                             " entries for a system of " + std::to_string(n_));
    auto* h = header();
    double* rhs1 = at<double>(worker_->shared(), h->off_rhs);
    double* red1 = at<double>(worker_->shared(), h->off_red);
    rhs0_.resize(n_local_[0]), red0_.resize(ng_);
    auto load = [&] {
      for (int k = 0; k < ni_[0]; ++k) rhs0_[k] = b[vars_[0][k]];
      for (int k = 0; k < ni_[1]; ++k) rhs1[k] = b[vars_[1][k]];
      for (int g = 0; g < ng_; ++g) {
        rhs0_[ni_[0] + g] = b[gamma_[g]];
        rhs1[ni_[1] + g] = 0;  // the interface's own entries are all in subdomain 1
      }
    };
    load();
    worker_->send(kReduce);
    const int r0 = dom0_.solve(1, rhs0_.data(), red0_.data());
    worker_->wait();
    check(r0, dom0_.id().infog[1], "solve (subdomain 1)");
    check(h->infog1, h->infog2, "solve (subdomain 2)");
    Eigen::Map<Eigen::VectorXd> g0(red0_.data(), ng_), g1(red1, ng_);
    const Eigen::VectorXd xg =
        interface_scale_.size() == 0
            ? Eigen::VectorXd(interface_.solve(g0 + g1))
            : Eigen::VectorXd(interface_scale_.asDiagonal() *
                              interface_.solve(interface_scale_.asDiagonal() * (g0 + g1)));
    g0 = xg, g1 = xg;
    load();
    worker_->send(kExpand);
    const int e0 = dom0_.solve(2, rhs0_.data(), red0_.data());
    worker_->wait();
    check(e0, dom0_.id().infog[1], "solve (subdomain 1)");
    check(h->infog1, h->infog2, "solve (subdomain 2)");
    for (int k = 0; k < ni_[0]; ++k) b[vars_[0][k]] = rhs0_[k];
    for (int k = 0; k < ni_[1]; ++k) b[vars_[1][k]] = rhs1[k];
    for (int g = 0; g < ng_; ++g) b[gamma_[g]] = xg[g];
    stats_.t_solve += now() - t0;
    ++stats_.solves;
  }

 private:
  // f(i, j, value) for every entry of A, in the order that fixes the subdomains' entry order
  template <class F>
  static void for_each_entry(const SystemView& A, F&& f) {
    const auto rp = A.base->row_ptr();
    const auto cols = A.base->cols();
    const auto v = A.base->values();
    for (int i = 0; i < A.base->n(); ++i)
      for (int q = rp[i]; q < rp[i + 1]; ++q) f(i, cols[q], v[q]);
    for (std::size_t e = 0; e < A.extra_i.size(); ++e) f(A.extra_i[e], A.extra_j[e], A.extra_v[e]);
  }
  // subdomain of entry (i, j): 0 or 1; −1 if it couples the two subdomains
  int sub_of(int i, int j) const {
    const int pi = part_[i], pj = part_[j];
    if (pi == 2) return pj == 2 ? 0 : pj;
    return pj == 2 || pj == pi ? pi : -1;
  }
  // local index in subdomain s (its interior first, then the interface)
  int local(int i, int s) const { return part_[i] == 2 ? ni_[s] + loc_[i] : loc_[i]; }

  // The split of this pattern, or false (then one instance solves the whole system): needs our
  // pivot order with a top split, two non-empty subdomains and an interface, no entry coupling the
  // two subdomains, and enough unknowns for the split to pay (split_min_unknowns). The extra interface dofs
  // (set_domain_split) leave the subdomains' interiors for the interface.
  bool plan(const SystemView& A) {
    n_ = A.n;
    if (order_.size() != static_cast<std::size_t>(n_) || n1_ <= 0 || n2_ <= 0 || n1_ + n2_ >= n_ ||
        n_ < split_min_unknowns_)
      return false;
    part_.assign(n_, 0);
    loc_.assign(n_, 0);
    for (int v : extra_)
      if (v < 0 || v >= n_) return false;
    for (int v : extra_) part_[v] = 3;  // marked
    vars_[0].clear(), vars_[1].clear(), gamma_.clear();
    for (int k = 0; k < n_; ++k) {
      const int v = order_[k];
      const int p = part_[v] == 3 || k >= n1_ + n2_ ? 2 : k < n1_ ? 0 : 1;
      part_[v] = static_cast<char>(p);
      auto& list = p == 2 ? gamma_ : vars_[p];
      loc_[v] = static_cast<int>(list.size());
      list.push_back(v);
    }
    ng_ = static_cast<int>(gamma_.size());
    ni_[0] = static_cast<int>(vars_[0].size()), ni_[1] = static_cast<int>(vars_[1].size());
    n_local_[0] = ni_[0] + ng_, n_local_[1] = ni_[1] + ng_;
    n_entries_[0] = n_entries_[1] = 0;
    bool coupled = false;
    for_each_entry(A, [&](int i, int j, double) {
      const int s = sub_of(i, j);
      if (s < 0)
        coupled = true;
      else
        ++n_entries_[s];
    });
    if (coupled) return false;
    return true;
  }

  // The values in the entry order of analyze() (no map kept: ≈ 5 ms to redo the split against
  // 13 MB for a map on the paper mesh, which is within 1 % of the 400 MB target).
  void scatter_values(const SystemView& A) {
    double* a1 = at<double>(worker_->shared(), header()->off_a);
    std::size_t k0 = 0, k1 = 0;
    for_each_entry(A, [&](int i, int j, double v) { (sub_of(i, j) == 0 ? a0_[k0++] : a1[k1++]) = v; });
  }

  Shared* header() const { return static_cast<Shared*>(worker_->shared()); }
  // offsets of the worker's arrays in the shared mapping (into h); returns the bytes needed
  std::size_t layout(std::size_t nnz1, Shared& h) const {
    auto align = [](std::size_t x) { return (x + 63) / 64 * 64; };
    std::size_t off = align(sizeof(Shared));
    h.off_irn = off, off = align(off + nnz1 * sizeof(int));
    h.off_jcn = off, off = align(off + nnz1 * sizeof(int));
    h.off_a = off, off = align(off + nnz1 * sizeof(double));
    h.off_rhs = off, off = align(off + static_cast<std::size_t>(n_local_[1]) * sizeof(double));
    h.off_red = off, off = align(off + static_cast<std::size_t>(ng_) * sizeof(double));
    h.off_schur = off, off = align(off + static_cast<std::size_t>(ng_) * ng_ * sizeof(double));
    return off;
  }
  static void check(int infog1, int infog2, const char* what) {
    if (const std::string msg = detail::failure(infog1, infog2, what); !msg.empty())
      throw std::runtime_error(msg);
  }

  int ordering_, split_min_unknowns_;
  std::vector<int> order_;
  int n1_ = 0, n2_ = 0, ng_ = 0, n_ = 0;
  bool split_ = false;
  std::unique_ptr<DirectSolver> single_;
  std::vector<char> part_;
  std::vector<int> loc_;
  std::vector<int> extra_, vars_[2], gamma_;  // interior dofs of each subdomain, interface dofs
  int ni_[2] = {0, 0}, n_local_[2] = {0, 0};
  std::size_t n_entries_[2] = {0, 0};
  SchurDomain dom0_;
  std::vector<int> irn0_, jcn0_;
  std::vector<double> a0_, rhs0_, red0_, schur0_;
  Eigen::PartialPivLU<Eigen::MatrixXd> interface_;
  Eigen::VectorXd interface_scale_;  // empty, or D of the equilibrated interface system (factorize)
  std::unique_ptr<detail::WorkerProcess> worker_;  // after dom0_: ends before it
};

}  // namespace

std::int64_t solver_workers_peak_memory_bytes() { return detail::WorkerProcess::peak_memory_bytes(); }

namespace detail {
std::unique_ptr<DirectSolver> make_domain_split_solver(int ordering, int split_min_unknowns) {
  return std::make_unique<DomainSplitSolver>(ordering, split_min_unknowns);
}
}  // namespace detail

}  // namespace moldfill::linalg
