// The direct solvers of src/linalg on small systems against a dense Eigen solve: MUMPS (one
// instance), UMFPACK and the two-subdomain solver (split for real: the threshold lowered to 0),
// symmetric positive definite and indefinite, extra entries (SystemView), refactorization with new
// values on an analysed pattern, repeated solves with one factorization, and the size errors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "linalg/DirectSolver.h"
#include "linalg/SymmetricMatrix.h"

using namespace moldfill;

namespace {

// A chain 0 − 1 − … − (n−1) (tridiagonal) plus the entry (0, n−1): diagonal d(i), off-diagonals
// −1 and 0.5. The pivot order {0..m−1, m+1..n−2, m, n−1} with n_first = m, n_second = n − m − 2
// splits it at dof m (and the corner entry at n − 1, an interface dof too).
struct Chain {
  int n = 0;
  linalg::SymmetricMatrix A;
};
Chain chain(int n, double (*diag)(int)) {
  std::vector<std::pair<int, int>> entries;
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i);
  for (int i = 0; i + 1 < n; ++i) entries.emplace_back(i, i + 1);
  entries.emplace_back(0, n - 1);
  Chain c{n, linalg::SymmetricMatrix(n, std::move(entries))};
  auto v = c.A.values();
  for (int i = 0; i < n; ++i) v[c.A.find(i, i)] = diag(i);
  for (int i = 0; i + 1 < n; ++i) v[c.A.find(i, i + 1)] = -1;
  v[c.A.find(0, n - 1)] = 0.5;
  return c;
}
double spd_diag(int i) { return 4 + 0.1 * i; }
double indefinite_diag(int i) { return (i % 2 ? -3.0 : 3.5) + 0.01 * i; }

Eigen::MatrixXd dense(const linalg::SystemView& s) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(s.n, s.n);
  const auto rp = s.base->row_ptr();
  const auto cols = s.base->cols();
  const auto vals = s.base->values();
  for (int i = 0; i < s.base->n(); ++i)
    for (int k = rp[i]; k < rp[i + 1]; ++k) {
      M(i, cols[k]) += vals[k];
      if (cols[k] != i) M(cols[k], i) += vals[k];
    }
  for (std::size_t k = 0; k < s.extra_i.size(); ++k) {
    M(s.extra_i[k], s.extra_j[k]) += s.extra_v[k];
    if (s.extra_i[k] != s.extra_j[k]) M(s.extra_j[k], s.extra_i[k]) += s.extra_v[k];
  }
  return M;
}

std::vector<double> rhs(int n) {
  std::vector<double> b(n);
  for (int i = 0; i < n; ++i) b[i] = std::sin(1.0 + i) + 0.25 * i;
  return b;
}

// max |x − x_dense| / max |x_dense|
double error_vs_dense(const linalg::SystemView& s, const std::vector<double>& b,
                      const std::vector<double>& x) {
  const Eigen::VectorXd ref = dense(s).fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), s.n));
  return (Eigen::Map<const Eigen::VectorXd>(x.data(), s.n) - ref).cwiseAbs().maxCoeff() /
         ref.cwiseAbs().maxCoeff();
}

enum class Kind { mumps, umfpack, split };
const char* kind_name(Kind k) {
  return k == Kind::mumps ? "mumps" : k == Kind::umfpack ? "umfpack" : "split";
}

// The solver of kind k, given a pivot order for a chain of n_chain dofs followed by n_extra more
// dofs: the chain's halves {0..m−1} and {m+1..n_chain−2} are the two subdomains, dof m, the chain's
// last dof and the extra ones the interface (the split solver takes it; MUMPS takes the order;
// UMFPACK ignores both).
std::unique_ptr<linalg::DirectSolver> solver_for(Kind k, int n_chain, int n_extra = 0) {
  auto s = k == Kind::umfpack ? linalg::make_solver(linalg::Backend::umfpack)
                              : linalg::make_solver(linalg::Backend::mumps, -1, k == Kind::split ? 2 : 1);
  const int m = n_chain / 2;
  std::vector<int> order;
  for (int i = 0; i < n_chain - 1; ++i)
    if (i != m) order.push_back(i);
  order.push_back(m);
  for (int i = n_chain - 1; i < n_chain + n_extra; ++i) order.push_back(i);
  s->set_pivot_order(order);
  s->set_domain_split(m, n_chain - m - 2, {});
  return s;
}

// While a split solver of this kind is alive after its analysis: did it split?
void expect_split_if(Kind k) {
  if (k == Kind::split) {
    EXPECT_GT(linalg::solver_workers_peak_memory_bytes(), 0) << "the system was not split";
  }
}

// The split solver splits systems of any size while this lives.
struct SplitAnySize {
  linalg::ScopedParallelism parallelism{{1, 0}};
};

class Solvers : public ::testing::TestWithParam<Kind> {
 protected:
  SplitAnySize split_any_size_;
};

}  // namespace

TEST_P(Solvers, SolveSpdAndIndefiniteChainsAsTheDenseSolve) {
  for (auto diag : {spd_diag, indefinite_diag}) {
    const Chain c = chain(41, diag);
    auto s = solver_for(GetParam(), c.n);
    const auto sys = linalg::view(c.A);
    s->analyze(sys);
    s->factorize(sys);
    std::vector<double> x = rhs(c.n);
    s->solve(x);
    EXPECT_LT(error_vs_dense(sys, rhs(c.n), x), 1e-12) << (diag == spd_diag ? "SPD" : "indefinite");
    expect_split_if(GetParam());
    EXPECT_EQ(s->stats().analyses, 1);
    EXPECT_EQ(s->stats().factorizations, 1);
    EXPECT_EQ(s->stats().solves, 1);
  }
}

// Extra entries (a multiplier row coupling dofs 3 and 30, in either triangle) on top of the base.
TEST_P(Solvers, ExtraEntriesAddToTheBase) {
  const Chain c = chain(41, spd_diag);
  const int n = c.n + 1;  // one extra row: λ with u_3 − u_30 = b_λ
  const std::vector<int> ei = {3, c.n, c.n};
  const std::vector<int> ej = {c.n, 30, c.n};
  const std::vector<double> ev = {1.0, -1.0, 0.0};
  const linalg::SystemView sys{&c.A, n, ei, ej, ev};
  auto s = solver_for(GetParam(), c.n, 1);
  s->analyze(sys);
  s->factorize(sys);
  std::vector<double> x = rhs(n);
  s->solve(x);
  EXPECT_LT(error_vs_dense(sys, rhs(n), x), 1e-12);
  expect_split_if(GetParam());
  EXPECT_NEAR(x[3] - x[30], rhs(n)[c.n], 1e-12);
}

// One analysis, two factorizations with different values: the second solve is that of the new
// matrix; a factorization serves several solves.
TEST_P(Solvers, RefactorizationOnTheAnalysedPatternAndRepeatedSolves) {
  Chain c = chain(41, spd_diag);
  auto s = solver_for(GetParam(), c.n);
  const auto sys = linalg::view(c.A);
  s->analyze(sys);
  s->factorize(sys);
  std::vector<double> x1 = rhs(c.n);
  s->solve(x1);
  const Chain d = chain(41, indefinite_diag);
  std::copy(d.A.values().begin(), d.A.values().end(), c.A.values().begin());
  s->factorize(sys);
  std::vector<double> x2 = rhs(c.n), x3 = rhs(c.n);
  s->solve(x2);
  s->solve(x3);
  EXPECT_LT(error_vs_dense(sys, rhs(c.n), x2), 1e-12);
  EXPECT_EQ(x2, x3) << "two solves with one factorization differ";
  expect_split_if(GetParam());
  EXPECT_GT(std::abs(x2[5] - x1[5]), 1e-3) << "the second factorization did not take the new values";
  EXPECT_EQ(s->stats().analyses, 1);
  EXPECT_EQ(s->stats().factorizations, 2);
  EXPECT_EQ(s->stats().solves, 3);
}

TEST_P(Solvers, RightHandSideOfTheWrongSizeIsRefusedWithBothSizes) {
  const Chain c = chain(41, spd_diag);
  auto s = solver_for(GetParam(), c.n);
  s->analyze(linalg::view(c.A));
  s->factorize(linalg::view(c.A));
  std::vector<double> b(40, 1.0);
  try {
    s->solve(b);
    FAIL() << "no error for a right-hand side of 40 entries";
  } catch (const std::logic_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("40"), std::string::npos) << msg;
    EXPECT_NE(msg.find("41"), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(Linalg, Solvers, ::testing::Values(Kind::mumps, Kind::umfpack, Kind::split),
                         [](const auto& info) { return std::string(kind_name(info.param)); });

TEST(Linalg, SplitSolverRunsAWorkerOnlyWhenItSplits) {
  SplitAnySize any;
  const Chain c = chain(41, spd_diag);
  {
    auto s = solver_for(Kind::split, c.n);
    s->analyze(linalg::view(c.A));
    s->factorize(linalg::view(c.A));
    EXPECT_GT(linalg::solver_workers_peak_memory_bytes(), 0) << "the system was not split";
  }
  EXPECT_EQ(linalg::solver_workers_peak_memory_bytes(), 0) << "the worker outlived its solver";
  {
    auto s = linalg::make_solver(linalg::Backend::mumps, -1, 2);  // no domain split given
    s->analyze(linalg::view(c.A));
    s->factorize(linalg::view(c.A));
    std::vector<double> x = rhs(c.n);
    s->solve(x);
    EXPECT_EQ(linalg::solver_workers_peak_memory_bytes(), 0) << "split without a domain split";
    EXPECT_LT(error_vs_dense(linalg::view(c.A), rhs(c.n), x), 1e-12);
  }
}

TEST(Linalg, PivotOrderOfTheWrongSizeIsRefusedWithBothSizes) {
  const Chain c = chain(41, spd_diag);
  auto s = linalg::make_solver(linalg::Backend::mumps, -1, 1);
  s->set_pivot_order({0, 1, 2});
  try {
    s->analyze(linalg::view(c.A));
    FAIL() << "no error for a pivot order of 3 dofs";
  } catch (const std::logic_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("3 dofs"), std::string::npos) << msg;
    EXPECT_NE(msg.find("41"), std::string::npos) << msg;
  }
}

TEST(Linalg, FactorizeWithAnotherPatternIsRefusedWithBothCounts) {
  for (Kind k : {Kind::mumps, Kind::split}) {
    SplitAnySize any;
    const Chain c = chain(41, spd_diag), d = chain(43, spd_diag);
    auto s = solver_for(k, c.n);
    s->analyze(linalg::view(c.A));
    try {
      s->factorize(linalg::view(d.A));
      FAIL() << kind_name(k) << ": no error for a pattern of " << d.A.nnz() << " entries";
    } catch (const std::logic_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(std::to_string(d.A.nnz())), std::string::npos) << msg;
      EXPECT_NE(msg.find(std::to_string(c.A.nnz())), std::string::npos) << msg;
    }
  }
}

TEST(Linalg, SymmetricMatrixMultipliesWithBothTriangles) {
  const Chain c = chain(7, indefinite_diag);
  std::vector<double> x = rhs(7), y(7);
  c.A.multiply(x, y);
  const Eigen::VectorXd ref = dense(linalg::view(c.A)) * Eigen::Map<const Eigen::VectorXd>(x.data(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(y[i], ref(i), 1e-14) << i;
  EXPECT_EQ(c.A.find(6, 0), c.A.find(0, 6));
  EXPECT_EQ(c.A.find(0, 3), -1);
}

// The parallelism in force is that of the innermost live ScopedParallelism; the one before comes
// back when it ends, also when it ends by an exception.
TEST(Linalg, ScopedParallelismRestoresThePreviousSettings) {
  EXPECT_EQ(linalg::thread_count(), 1);
  {
    const linalg::ScopedParallelism two({2, 123});
    EXPECT_EQ(linalg::thread_count(), 2);
    EXPECT_EQ(linalg::parallelism().split_min_unknowns, 123);
    try {
      const linalg::ScopedParallelism one({0, -1});
      EXPECT_EQ(linalg::thread_count(), 1) << "0 threads means 1";
      throw std::runtime_error("leave");
    } catch (const std::runtime_error&) {
    }
    EXPECT_EQ(linalg::thread_count(), 2);
    EXPECT_EQ(linalg::parallelism().split_min_unknowns, 123);
  }
  EXPECT_EQ(linalg::thread_count(), 1);
  EXPECT_EQ(linalg::parallelism().split_min_unknowns, -1);
}

// A split solver keeps the threshold in force when it was made: 41 unknowns split with a threshold
// of 41, not with 42.
TEST(Linalg, SplitSolverTakesTheThresholdInForceWhenMade) {
  const Chain c = chain(41, spd_diag);
  for (int threshold : {41, 42}) {
    std::unique_ptr<linalg::DirectSolver> s;
    {
      const linalg::ScopedParallelism p({2, threshold});
      s = solver_for(Kind::split, c.n);
    }
    s->analyze(linalg::view(c.A));
    s->factorize(linalg::view(c.A));
    EXPECT_EQ(linalg::solver_workers_peak_memory_bytes() > 0, threshold == 41) << "threshold " << threshold;
  }
}
