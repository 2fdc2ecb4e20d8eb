#include "thermal/EnergyOperator.h"

#include <Eigen/CholmodSupport>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "fe/Elements.h"

namespace moldfill::thermal {

using mesh::Side;

namespace {
struct Tables {
  fe::QuadratureRule vol;
  std::vector<double> s, w;  // 1D Gauss points on [-1, 1]
  Tables() : vol(fe::gauss_square(3)) { fe::gauss_legendre(3, s, w); }
};
const Tables& tables() {
  static const Tables t;
  return t;
}
}  // namespace

// CHOLMOD's supernodal Cholesky (SuiteSparse, with OpenBLAS), ordered once for the fixed pattern
// (docs/decisions.md "Heat": about 4x faster than Eigen's simplicial LDLᵀ on the paper's mesh).
struct EnergyOperator::Factor {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;

  int analyses = 0, factorizations = 0;
  bool current = false;  // the factorization is of the matrix assembled last
  int cg_solves = 0, direct_solves = 0, direct_left = 0, cg_budget = 0;
  long cg_iterations = 0;
};

EnergyOperator::~EnergyOperator() = default;

EnergyOperator::EnergyOperator(const mesh::Grid& grid) : grid_(grid), factor_(std::make_unique<Factor>()) {
  const int nx = grid.nx(), ny = grid.ny(), n_el = grid.n_elements();
  const bool per = grid.periodic_x();
  for (int j = 0; j < ny; ++j)
    for (int I = per ? 1 : 0; I <= nx; ++I) {
      Edge E;
      E.vertical = true;
      E.m = I > 0 ? grid.element(I - 1, j) : -1;
      E.p = I < nx ? grid.element(I, j) : (per ? grid.element(0, j) : -1);
      edges_.push_back(E);
    }
  for (int J = 0; J <= ny; ++J)
    for (int i = 0; i < nx; ++i) {
      Edge E;
      E.vertical = false;
      E.m = J > 0 ? grid.element(i, J - 1) : -1;
      E.p = J < ny ? grid.element(i, J) : -1;
      edges_.push_back(E);
    }
  // the pattern: every element's block and both off-diagonal blocks of every interior edge
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(16 * (n_el + 2 * edges_.size()));
  auto block = [&](int a, int b) {
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) t.emplace_back(4 * a + k, 4 * b + l, 0.0);
  };
  for (int e = 0; e < n_el; ++e) block(e, e);
  for (const auto& E : edges_)
    if (E.m >= 0 && E.p >= 0) block(E.m, E.p), block(E.p, E.m);
  A_.resize(4 * n_el, 4 * n_el);
  A_.setFromTriplets(t.begin(), t.end());
  A_.makeCompressed();
  auto offset = [&](int r, int c) {
    const int* inner = A_.innerIndexPtr();
    const int* begin = inner + A_.outerIndexPtr()[c];
    const int* end = inner + A_.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(begin, end, r) - inner);
  };
  diag_offset_.resize(n_el);
  for (int e = 0; e < n_el; ++e)
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) diag_offset_[e][4 * k + l] = offset(4 * e + k, 4 * e + l);
  for (auto& E : edges_)
    if (E.m >= 0 && E.p >= 0)
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l) {
          E.offset[4 * k + l] = offset(4 * E.m + k, 4 * E.p + l);
          E.offset[16 + 4 * k + l] = offset(4 * E.p + k, 4 * E.m + l);
        }
  Mc_.resize(n_el);
  g_.assign(4 * n_el, 0.0);
}

void EnergyOperator::assemble(const Materials& mat, const WallCondition& wall, double peclet, double dt) {
  if (!(peclet > 0)) throw std::invalid_argument("energy: the Peclet number must be positive");
  factor_->current = false;
  const auto& T = tables();
  const double hx = grid_.hx(), ip = 1 / peclet, idt = std::isfinite(dt) ? 1 / dt : 0.0;
  peclet_ = peclet;
  double* val = A_.valuePtr();
  std::fill(val, val + A_.nonZeros(), 0.0);
  std::fill(g_.begin(), g_.end(), 0.0);
  boundary_.clear();
  const int n_el = grid_.n_elements();
  // elements: M_c / Δt + (1/Pe) ∫ k* ∇N_k·∇N_l
  // the blocks of elements and edges where c* = k* = 1 at every quadrature point (the melt away from
  // the front and the disks) are the same for every such element of a row: computed once by the same
  // code (the same values bit for bit) and copied after (reset when Pe changes)
  if (ip != cache_ip_) {
    cache_ip_ = ip;
    melt_element_.assign(grid_.ny(), std::nullopt);
    melt_vertical_.assign(grid_.ny(), std::nullopt);
    melt_horizontal_.assign(grid_.ny(), std::nullopt);
  }
  const int n_q = T.vol.size();
  for (int e = 0; e < n_el; ++e) {
    const int row = grid_.element_j(e);
    const double hy = grid_.hy(row), J = 0.25 * hx * hy;
    std::array<std::array<double, 2>, 9> cks;
    bool melt = true;
    for (int q = 0; q < n_q; ++q) {
      cks[q] = mat.capacity_conductivity(e, T.vol.xi[q], T.vol.eta[q]);
      melt = melt && cks[q][0] == 1 && cks[q][1] == 1;
    }
    if (melt && melt_element_[row]) {
      const auto& c = *melt_element_[row];
      Mc_[e] = c[0];
      for (int kl = 0; kl < 16; ++kl) val[diag_offset_[e][kl]] += idt * c[0][kl] + ip * c[1][kl];
      continue;
    }
    std::array<double, 16> M{}, K{};
    for (int q = 0; q < n_q; ++q) {
      const auto& ck = cks[q];
      const auto N = fe::Q1::values(T.vol.xi[q], T.vol.eta[q]);
      std::array<double, 4> gx{}, gy{};
      fe::Q1::gradients(T.vol.xi[q], T.vol.eta[q], gx, gy);
      const double wq = T.vol.w[q] * J;
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l) {
          M[4 * k + l] += wq * ck[0] * N[k] * N[l];
          K[4 * k + l] += wq * ck[1] * (4 / (hx * hx) * gx[k] * gx[l] + 4 / (hy * hy) * gy[k] * gy[l]);
        }
    }
    Mc_[e] = M;
    for (int kl = 0; kl < 16; ++kl) val[diag_offset_[e][kl]] += idt * M[kl] + ip * K[kl];
    if (melt) melt_element_[row] = std::array<std::array<double, 16>, 2>{M, K};
  }
  // edges
  for (const auto& E : edges_) {
    const bool interior = E.m >= 0 && E.p >= 0;
    const int e_in = E.m >= 0 ? E.m : E.p;
    const double hy_in = grid_.hy(grid_.element_j(e_in));
    const double len = E.vertical ? hy_in : hx;
    // reference coordinates of the edge points in m (side +) and p (side −)
    auto ref = [&](bool in_m, double s) -> std::array<double, 2> {
      const double c = in_m ? 1.0 : -1.0;
      return E.vertical ? std::array<double, 2>{c, s} : std::array<double, 2>{s, c};
    };
    auto trace = [&](int e, bool in_m, double s, std::array<double, 4>& N, std::array<double, 4>& dn) {
      const auto r = ref(in_m, s);
      N = fe::Q1::values(r[0], r[1]);
      std::array<double, 4> gx{}, gy{};
      fe::Q1::gradients(r[0], r[1], gx, gy);
      const double hy = grid_.hy(grid_.element_j(e));
      for (int k = 0; k < 4; ++k) dn[k] = E.vertical ? 2 / hx * gx[k] : 2 / hy * gy[k];  // along +n
      return mat.capacity_conductivity(e, r[0], r[1])[1];
    };
    if (interior) {
      const double hn =
          E.vertical ? hx : std::min(grid_.hy(grid_.element_j(E.m)), grid_.hy(grid_.element_j(E.p)));
      std::array<std::array<double, 4>, 3> Nm{}, Np{}, dm{}, dp{};
      std::array<double, 3> km{}, kp{};
      bool melt = true;
      for (int q = 0; q < 3; ++q) {
        km[q] = trace(E.m, true, T.s[q], Nm[q], dm[q]), kp[q] = trace(E.p, false, T.s[q], Np[q], dp[q]);
        melt = melt && km[q] == 1 && kp[q] == 1;
      }
      auto& cached = (E.vertical ? melt_vertical_ : melt_horizontal_)[grid_.element_j(E.p)];
      std::array<std::array<double, 16>, 4> blocks{};
      auto& [Amm, Amp, Apm, App] = blocks;
      if (melt && cached) blocks = *cached;
      for (int q = 0; q < 3 && !(melt && cached); ++q) {
        const double wq = 0.5 * len * T.w[q] * ip, sigma = penalty * std::max(km[q], kp[q]) / hn;
        // A[i][j] += wq (−½ k_b dn_bj ε_a N_ai − ½ k_a dn_ai ε_b N_bj + σ ε_a ε_b N_ai N_bj)
        auto add = [&](std::array<double, 16>& B, const std::array<double, 4>& Na,
                       const std::array<double, 4>& da, double ka, double ea, const std::array<double, 4>& Nb,
                       const std::array<double, 4>& db, double kb, double eb) {
          for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
              B[4 * i + j] += wq * (-0.5 * kb * db[j] * ea * Na[i] - 0.5 * ka * da[i] * eb * Nb[j] +
                                    sigma * ea * eb * Na[i] * Nb[j]);
        };
        add(Amm, Nm[q], dm[q], km[q], 1, Nm[q], dm[q], km[q], 1);
        add(Amp, Nm[q], dm[q], km[q], 1, Np[q], dp[q], kp[q], -1);
        add(Apm, Np[q], dp[q], kp[q], -1, Nm[q], dm[q], km[q], 1);
        add(App, Np[q], dp[q], kp[q], -1, Np[q], dp[q], kp[q], -1);
      }
      if (melt && !cached) cached = blocks;
      for (int kl = 0; kl < 16; ++kl) {
        val[diag_offset_[E.m][kl]] += Amm[kl];
        val[diag_offset_[E.p][kl]] += App[kl];
        val[E.offset[kl]] += Amp[kl];
        val[E.offset[16 + kl]] += Apm[kl];
      }
      continue;
    }
    // boundary edge: the inside element e_in, outward normal = +n on right/top, −n on left/bottom
    const bool in_m = E.m >= 0;
    const Side side = E.vertical ? (in_m ? Side::right : Side::left) : (in_m ? Side::top : Side::bottom);
    const double sign = in_m ? 1.0 : -1.0;
    const auto c0 = grid_.element_center(e_in);
    const double s0 = E.vertical ? c0[1] - 0.5 * hy_in : c0[0] - 0.5 * hx;
    const double hn = E.vertical ? hx : hy_in;
    BoundaryTerm B;
    B.e = e_in;
    B.side = static_cast<int>(side);
    bool any = false;
    std::array<double, 16> Ab{};
    for (int q = 0; q < 3; ++q) {
      const WallPoint wp = wall(side, s0 + 0.5 * len * (1 + T.s[q]));
      B.kind[q] = wp.kind;
      B.value[q] = wp.value;
      if (wp.kind == WallPoint::natural) continue;
      any = true;
      std::array<double, 4> N{}, dn{};
      const double k = trace(e_in, in_m, T.s[q], N, dn);
      for (auto& d : dn) d *= sign;
      const double wq = 0.5 * len * T.w[q] * ip, sigma = penalty * k / hn;
      B.w[q] = wq, B.k[q] = k, B.sigma[q] = sigma, B.N[q] = N, B.dn[q] = dn;
      for (int i = 0; i < 4; ++i) {
        if (wp.kind == WallPoint::dirichlet) {
          g_[4 * e_in + i] += wq * (-k * dn[i] * wp.value + sigma * wp.value * N[i]);
          for (int j = 0; j < 4; ++j)
            Ab[4 * i + j] += wq * (-k * dn[j] * N[i] - k * dn[i] * N[j] + sigma * N[i] * N[j]);
        } else {
          for (int j = 0; j < 4; ++j) Ab[4 * i + j] += wq * wp.value * N[i] * N[j];
        }
      }
    }
    if (!any) continue;
    for (int kl = 0; kl < 16; ++kl) val[diag_offset_[e_in][kl]] += Ab[kl];
    boundary_.push_back(B);
  }
}

void EnergyOperator::analyze() {
  if (factor_->analyses == 0) {
    // METIS nested dissection (measured on the paper's mesh: 0.30 s a factorization against AMD's
    // 0.41-0.50 s, docs/decisions.md)
    auto& cm = factor_->llt.cholmod();
    cm.nmethods = 1;
    cm.method[0].ordering = CHOLMOD_METIS;
    cm.postorder = 1;
    factor_->llt.analyzePattern(A_);
    ++factor_->analyses;
    // CG's budget: as many iterations as cost the factorization's flops and one solve (an
    // iteration: the product with A, the blocks' inverses, two dots and three updates)
    const double n = n_dofs(), fl = cm.fl + 4 * cm.lnz;
    factor_->cg_budget =
        static_cast<int>(std::clamp(fl / (2.0 * static_cast<double>(A_.nonZeros()) + 18 * n), 10.0, 2000.0));
  }
}

void EnergyOperator::factorize() {
  analyze();
  factor_->llt.factorize(A_);
  ++factor_->factorizations;
  factor_->current = true;
  if (factor_->llt.info() != Eigen::Success)
    throw std::runtime_error(
        "energy: the factorization of the diffusion system failed (not positive definite)");
}

int EnergyOperator::analyses() const { return factor_->analyses; }
int EnergyOperator::factorizations() const { return factor_->factorizations; }

void EnergyOperator::solve(std::span<double> b) {
  if (!factor_->current) factorize();
  Eigen::Map<Eigen::VectorXd> x(b.data(), static_cast<Eigen::Index>(b.size()));
  const Eigen::VectorXd r = factor_->llt.solve(x);
  x = r;
  ++factor_->direct_solves;
}

int EnergyOperator::conjugate_gradients(std::span<double> x_io, std::span<const double> b, double tol,
                                        int max_iterations) const {
  const int n = n_dofs();
  const Eigen::Map<const Eigen::VectorXd> rhs(b.data(), n);
  Eigen::Map<Eigen::VectorXd> x(x_io.data(), n);
  // the element blocks' inverses
  std::vector<Eigen::Matrix4d> inv(static_cast<std::size_t>(grid_.n_elements()));
  const double* val = A_.valuePtr();
  for (int e = 0; e < grid_.n_elements(); ++e) {
    Eigen::Matrix4d B;
    for (int kl = 0; kl < 16; ++kl) B(kl / 4, kl % 4) = val[diag_offset_[e][kl]];
    inv[e] = B.inverse();
  }
  auto precondition = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    for (int e = 0; e < grid_.n_elements(); ++e) z.segment<4>(4 * e) = inv[e] * r.segment<4>(4 * e);
  };
  Eigen::VectorXd r = rhs - A_ * x, z(n), p(n), Ap(n);
  precondition(r, z);
  p = z;
  double rz = r.dot(z);
  const double stop = tol * rhs.norm();
  int it = 0;
  while (r.norm() > stop) {
    if (it == max_iterations) return -it;
    ++it;
    Ap.noalias() = A_ * p;
    const double a = rz / p.dot(Ap);
    x += a * p, r -= a * Ap;
    precondition(r, z);
    const double rz2 = r.dot(z);
    p = z + (rz2 / rz) * p, rz = rz2;
  }
  return it;
}

void EnergyOperator::solve(std::span<double> b, std::span<const double> guess) {
  if (!iterative_) {
    solve(b);
    return;
  }
  if (factor_->direct_left > 0) {
    --factor_->direct_left;
    solve(b);
    return;
  }
  analyze();  // (once) for the iteration budget
  std::vector<double> x(guess.begin(), guess.end());
  const int it = conjugate_gradients(x, b, cg_tolerance, factor_->cg_budget);
  factor_->cg_iterations += std::abs(it);
  if (it < 0) {  // not converged: the factorization, for this solve and the next ones
    factor_->direct_left = direct_after_failure;
    solve(b);
    return;
  }
  // the heat balance: the residual's sum (the w = 1 row) to zero by a constant, 1ᵀA1 the sum of A
  const Eigen::Map<const Eigen::VectorXd> rhs(b.data(), n_dofs());
  Eigen::Map<Eigen::VectorXd> xv(x.data(), n_dofs());
  const double sum_A = Eigen::Map<const Eigen::VectorXd>(A_.valuePtr(), A_.nonZeros()).sum();
  const Eigen::VectorXd r = rhs - A_ * xv;
  xv.array() += r.sum() / sum_A;
  std::copy(x.begin(), x.end(), b.begin());
  ++factor_->cg_solves;
}

int EnergyOperator::cg_solves() const { return factor_->cg_solves; }
long EnergyOperator::cg_iterations() const { return factor_->cg_iterations; }
int EnergyOperator::direct_solves() const { return factor_->direct_solves; }
int EnergyOperator::cg_budget() const { return factor_->cg_budget; }

void EnergyOperator::mass_times(std::span<const double> theta, std::span<double> out) const {
  for (int e = 0; e < grid_.n_elements(); ++e)
    for (int k = 0; k < 4; ++k) {
      double s = 0;
      for (int l = 0; l < 4; ++l) s += Mc_[e][4 * k + l] * theta[4 * e + l];
      out[4 * e + k] = s;
    }
}

double EnergyOperator::capacity_integral(std::span<const double> theta) const {
  double sum = 0;
  for (int e = 0; e < grid_.n_elements(); ++e)
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l) sum += Mc_[e][4 * k + l] * theta[4 * e + l];
  return sum;
}

std::array<double, 4> EnergyOperator::boundary_inflow(std::span<const double> theta) const {
  std::array<double, 4> in{};
  for (const auto& B : boundary_) {
    const double* f = &theta[4 * B.e];
    for (int q = 0; q < 3; ++q) {
      if (B.kind[q] == WallPoint::natural) continue;
      double th = 0, dth = 0;
      for (int k = 0; k < 4; ++k) th += B.N[q][k] * f[k], dth += B.dn[q][k] * f[k];
      const double r = B.kind[q] == WallPoint::dirichlet ? -B.k[q] * dth + B.sigma[q] * (th - B.value[q])
                                                         : B.value[q] * th;
      in[B.side] -= B.w[q] * r;
    }
  }
  return in;
}

void EnergyOperator::add_source(std::span<const double> s_q, double coef, std::span<double> out) const {
  const auto& T = tables();
  std::array<std::array<double, 4>, 9> N{};
  for (int q = 0; q < 9; ++q) N[q] = fe::Q1::values(T.vol.xi[q], T.vol.eta[q]);
  for (int e = 0; e < grid_.n_elements(); ++e) {
    const double J = 0.25 * grid_.hx() * grid_.hy(grid_.element_j(e));
    for (int q = 0; q < 9; ++q) {
      const double v = coef * T.vol.w[q] * J * s_q[9 * e + q];
      for (int k = 0; k < 4; ++k) out[4 * e + k] += v * N[q][k];
    }
  }
}

}  // namespace moldfill::thermal
