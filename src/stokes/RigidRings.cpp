#include "stokes/RigidRings.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <span>
#include <thread>
#include <unordered_map>

#include "fe/Elements.h"
#include "linalg/DirectSolver.h"

namespace moldfill::stokes {

namespace {

using DivRows = std::array<std::array<double, 18>, 3>;
/// Per row kind (mesh::Grid::row_kind), the divergence rows of an element of that row.
using DivTable = std::vector<DivRows>;

/// The three P1disc divergence rows of one element of row j, ∫ psi_q ∂N_a/∂x and ∫ psi_q ∂N_a/∂y,
/// over the local dofs 2a (x) and 2a + 1 (y). The same for every element of a row.
DivRows element_div_rows(const mesh::Grid& grid, int j) {
  DivRows rows{};
  const auto rule = fe::gauss_square(3);
  const double hx = grid.hx(), hy = grid.hy(j);
  for (int q = 0; q < rule.size(); ++q) {
    std::array<double, 9> gx{}, gy{};
    fe::Q2::gradients(rule.xi[q], rule.eta[q], gx, gy);
    const auto psi = fe::P1disc::values(0.5 * hx * rule.xi[q], 0.5 * hy * rule.eta[q]);
    const double w = rule.w[q] * 0.25 * hx * hy;
    for (int r = 0; r < 3; ++r)
      for (int a = 0; a < 9; ++a) {
        rows[r][2 * a] += w * psi[r] * gx[a] * 2 / hx;
        rows[r][2 * a + 1] += w * psi[r] * gy[a] * 2 / hy;
      }
  }
  return rows;
}

DivTable element_div_table(const mesh::Grid& grid) {
  DivTable t(grid.n_row_kinds());
  for (int j = 0; j < grid.n_row_kinds(); ++j) t[j] = element_div_rows(grid, j);  // kind j is row j
  return t;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/// An orthonormal basis of the eigenvectors of the symmetric positive semi-definite G with
/// eigenvalues below `below`. Small G: dense eigensolver. Large G (clusters of many rings, where the
/// dense solver took 0.03–0.09 s for m ≈ 400–500): the dimension from the inertia of G − below·I
/// (sparse LDLᵀ, Sylvester), the basis by block inverse iteration with G + 1e-2·below·I and a
/// Rayleigh–Ritz step, from a fixed start block (deterministic).
Eigen::MatrixXd near_null_space(const Eigen::SparseMatrix<double>& G, double below) {
  const Eigen::Index m = G.rows();
  auto dense = [&] {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig{Eigen::MatrixXd(G)};
    Eigen::Index nd = 0;
    while (nd < m && eig.eigenvalues()(nd) < below) ++nd;
    return Eigen::MatrixXd(eig.eigenvectors().leftCols(nd));
  };
  if (m <= 150) return dense();
  Eigen::SparseMatrix<double> I(m, m);
  I.setIdentity();
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(G - below * I);
  if (ldlt.info() != Eigen::Success) return dense();
  Eigen::Index nd = 0;
  for (Eigen::Index i = 0; i < m; ++i) nd += ldlt.vectorD()(i) < 0;
  if (nd == 0) return Eigen::MatrixXd(m, 0);
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> inv(G + 1e-2 * below * I);
  if (inv.info() != Eigen::Success) return dense();
  const Eigen::Index k = std::min(m, nd + 4);
  Eigen::MatrixXd X(m, k);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < k; ++j) X(i, j) = std::sin(1.0 + 0.7 * static_cast<double>(i * (j + 1) + j));
  for (int it = 0; it < 6; ++it) {
    X = inv.solve(X);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
    X = qr.householderQ() * Eigen::MatrixXd::Identity(m, k);
  }
  const Eigen::MatrixXd H = X.transpose() * (G * X);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(H);
  return X * ritz.eigenvectors().leftCols(nd);
}

using Row = std::vector<std::pair<int, double>>;  // (column, value), normalised

/// The rows of the cluster rule for some points and elements: each point's two rows and the
/// elements' divergence rows, over the free velocity dofs of those elements, each row normalised.
/// The rows of a subset of a cluster's points and elements are the cluster's own rows (a point's
/// element, and every element's nodes, are among the columns either way).
struct ClusterRows {
  std::vector<Row> div_rows;
  std::vector<std::array<Row, 2>> point_rows;  // x and y component, per point in the given order
  Eigen::Index n_cols = 0;
};

ClusterRows cluster_rows(const mesh::Grid& grid, std::span<const char> fixed, const RigidRings& rr,
                         const std::vector<int>& cluster_points, const std::vector<int>& elements,
                         const DivTable& div_table) {
  ClusterRows out;
  std::unordered_map<int, int> col;  // free global velocity dof -> column
  for (int e : elements)
    for (int n : grid.element_q2_nodes(e))
      for (int c = 0; c < 2; ++c)
        if (!fixed[2 * n + c]) col.emplace(2 * n + c, static_cast<int>(col.size()));
  auto normalised = [](Row r) {
    double n2 = 0;
    for (const auto& [j, v] : r) n2 += v * v;
    if (n2 > 0)
      for (auto& [j, v] : r) v /= std::sqrt(n2);
    return r;
  };
  for (int e : elements) {
    const auto nodes = grid.element_q2_nodes(e);
    const DivRows& div = div_table[grid.row_kind(grid.element_j(e))];
    for (int r = 0; r < 3; ++r) {
      Row row;
      for (int a = 0; a < 9; ++a)
        for (int c = 0; c < 2; ++c)
          if (auto it = col.find(2 * nodes[a] + c); it != col.end())
            row.emplace_back(it->second, div[r][2 * a + c]);
      out.div_rows.push_back(normalised(std::move(row)));
    }
  }
  out.point_rows.resize(cluster_points.size());
  for (std::size_t r = 0; r < cluster_points.size(); ++r) {
    const auto& pt = rr.points[cluster_points[r]];
    const auto loc = grid.locate(pt.x, pt.y);
    const auto nodes = grid.element_q2_nodes(grid.element(loc.i, loc.j));
    const auto N = fe::Q2::values(loc.xi, loc.eta);
    for (int c = 0; c < 2; ++c) {
      Row row;
      for (int a = 0; a < 9; ++a)
        if (auto it = col.find(2 * nodes[a] + c); it != col.end()) row.emplace_back(it->second, N[a]);
      out.point_rows[r][c] = normalised(std::move(row));
    }
  }
  out.n_cols = static_cast<Eigen::Index>(col.size());
  return out;
}

/// G = A Aᵀ for A the rows of the points `rows` (indices into point_rows: rows 2r, 2r + 1) followed
/// by every divergence row. Sparse: rows of points and elements far apart do not meet.
Eigen::SparseMatrix<double> cluster_gram(const ClusterRows& cr, const std::vector<Eigen::Index>& rows) {
  const Eigen::Index np = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index m = 2 * np + static_cast<Eigen::Index>(cr.div_rows.size());
  std::vector<Eigen::Triplet<double>> t;
  auto put = [&](Eigen::Index i, const Row& row) {
    for (const auto& [j, v] : row) t.emplace_back(i, j, v);
  };
  for (Eigen::Index r = 0; r < np; ++r) {
    put(2 * r, cr.point_rows[rows[r]][0]);
    put(2 * r + 1, cr.point_rows[rows[r]][1]);
  }
  for (std::size_t d = 0; d < cr.div_rows.size(); ++d)
    put(2 * np + static_cast<Eigen::Index>(d), cr.div_rows[d]);
  Eigen::SparseMatrix<double, Eigen::RowMajor> A(m, cr.n_cols);
  A.setFromTriplets(t.begin(), t.end());
  return A * A.transpose();
}

/// The cluster rule (see drop_redundant_points) on these points and elements: drops points while the
/// smallest singular value of their rows is below tol. Returns the number of points dropped.
int drop_cluster_points(const mesh::Grid& grid, std::span<const char> fixed, RigidRings& rr,
                        const std::vector<int>& cluster_points, const std::vector<int>& elements,
                        const DivTable& div_table, double tol) {
  const ClusterRows cr = cluster_rows(grid, fixed, rr, cluster_points, elements, div_table);
  std::vector<char> keep(cluster_points.size(), 1);
  int dropped = 0;
  for (;;) {
    std::vector<Eigen::Index> rows;  // active point rows
    for (std::size_t r = 0; r < keep.size(); ++r)
      if (keep[r]) rows.push_back(static_cast<Eigen::Index>(r));
    if (rows.empty()) break;
    const Eigen::Index np = static_cast<Eigen::Index>(rows.size());
    // G = A Aᵀ: its smallest eigenvalue is σ_min². A sparse Cholesky of G − tol² I succeeds exactly
    // when σ_min > tol, at a small part of the cost of the eigenvalues, which are computed (dense)
    // only to choose the point to drop.
    const Eigen::SparseMatrix<double> Gs = cluster_gram(cr, rows);
    const Eigen::Index m = Gs.rows();
    if (m <= cr.n_cols) {
      if (m <= 150) {  // small (a ring or two): dense, without the sparse ordering's overhead
        Eigen::MatrixXd Gd(Gs);
        Gd.diagonal().array() -= tol * tol;
        if (Gd.llt().info() == Eigen::Success) break;
      } else {
        Eigen::SparseMatrix<double> shift(m, m);
        shift.setIdentity();
        const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(Gs - tol * tol * shift);
        if (llt.info() == Eigen::Success) break;
      }
    }
    const Eigen::MatrixXd basis = near_null_space(Gs, tol * tol);  // m × nd, orthonormal
    const Eigen::Index nd = basis.cols();
    if (nd == 0) break;
    // a point's weight in the whole near-null space (all eigenvalues below tol²): independent of
    // the basis returned for repeated eigenvalues, so mirror images tie
    std::unordered_map<int, int> active_in_ring;
    for (Eigen::Index r = 0; r < np; ++r) ++active_in_ring[rr.points[cluster_points[rows[r]]].particle];
    std::vector<double> wgt(static_cast<std::size_t>(np), 0.0);
    double wmax = 0, wsum = 0;
    for (Eigen::Index r = 0; r < np; ++r) {
      wgt[r] = basis.row(2 * r).squaredNorm() + basis.row(2 * r + 1).squaredNorm();
      wsum += wgt[r];
      // a free ring keeps at least 2 points (its motion is undetermined below that)
      if (active_in_ring[rr.points[cluster_points[rows[r]]].particle] <= 2) wgt[r] = -1;
      wmax = std::max(wmax, wgt[r]);
    }
    // the near-dependence lives in the divergence rows (not the points'), or only rings down to
    // 2 points are involved: nothing to drop
    if (wsum < 0.01 * static_cast<double>(nd) || wmax <= 0) break;
    // Which points: the one of largest weight in each basis vector (nd near-dependences need nd
    // rows gone; in a large cluster they are far apart, and dropping one point per pass took ~40
    // passes, 2 s a step with 900 particles on bench-450's mesh), and every point whose weight in
    // the whole space ties with one of those (mirror images go together).
    std::vector<double> chosen;  // whole-space weights of the points picked
    for (Eigen::Index j = 0; j < nd; ++j) {
      Eigen::Index best = -1;
      double best_w = 0;
      for (Eigen::Index r = 0; r < np; ++r) {
        if (wgt[r] < 0) continue;
        const double w = basis(2 * r, j) * basis(2 * r, j) + basis(2 * r + 1, j) * basis(2 * r + 1, j);
        if (w > best_w) best_w = w, best = r;
      }
      if (best >= 0 && wgt[best] >= 0.01 * wmax) chosen.push_back(wgt[best]);
    }
    if (chosen.empty()) chosen.push_back(wmax);
    std::map<int, int> dropped_in_ring;
    for (Eigen::Index r = 0; r < np; ++r) {
      if (wgt[r] < 0) continue;
      bool ties = false;
      for (double w : chosen) ties = ties || std::abs(wgt[r] - w) <= 1e-6 * w;
      const int ring = rr.points[cluster_points[rows[r]]].particle;
      if (!ties || active_in_ring[ring] - dropped_in_ring[ring] <= 2) continue;  // keep 2 a ring
      ++dropped_in_ring[ring];
      keep[rows[r]] = 0;
      rr.points[cluster_points[rows[r]]].active = false;
      ++dropped;
    }
  }
  return dropped;
}

/// The elements of a cluster, sorted: those that hold its active points, with both neighbours of a
/// point on a grid line (its row is the same in either; mirror images then see mirror elements),
/// and those whose centre a ring encloses (their divergence rows constrain the same dofs).
std::vector<int> elements_of(const mesh::Grid& grid, const RigidRings& rr, const std::vector<int>& pts) {
  std::vector<int> el;
  auto add = [&](int i, int j) {
    if (grid.periodic_x()) i = (i % grid.nx() + grid.nx()) % grid.nx();
    if (i >= 0 && i < grid.nx() && j >= 0 && j < grid.ny()) el.push_back(grid.element(i, j));
  };
  for (int k : pts) {
    const auto loc = grid.locate(rr.points[k].x, rr.points[k].y);
    constexpr double on_line = 1 - 1e-9;
    const int di = loc.xi <= -on_line ? -1 : loc.xi >= on_line ? 1 : 0;
    const int dj = loc.eta <= -on_line ? -1 : loc.eta >= on_line ? 1 : 0;
    for (int a : {0, di})
      for (int b : {0, dj}) add(loc.i + a, loc.j + b);
  }
  // enclosed elements: one pass per ring, its shape around the centre seen from its first point in
  // the list (the centre's periodic image next to that point)
  std::vector<int> seen;
  for (int k : pts) {
    const auto& p = rr.points[k];
    if (std::find(seen.begin(), seen.end(), p.particle) != seen.end()) continue;
    seen.push_back(p.particle);
    const auto& ring = rr.rings[p.particle];
    const particles::Circle shape{ring.shape.radius - ring.inset};  // the circle of its points
    const auto e = shape.half_extent();
    const double cx = p.x - p.rx, cy = p.y - p.ry;
    const int i0 = static_cast<int>(std::floor((cx - e[0]) / grid.hx())),
              i1 = static_cast<int>(std::floor((cx + e[0]) / grid.hx()));
    const int j0 = std::max(0, grid.row_floor(cy - e[1])),
              j1 = std::min(grid.ny() - 1, grid.row_floor(cy + e[1]));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        if (shape.contains((i + 0.5) * grid.hx() - cx, grid.q2_row_y(2 * j + 1) - cy)) add(i, j);
  }
  std::sort(el.begin(), el.end());
  el.erase(std::unique(el.begin(), el.end()), el.end());
  return el;
}

/// Clusters with more rows than this (≈ 60 rings of 16 points) take the windowed rule below.
constexpr Eigen::Index large_cluster_rows = 2000;

/// The cluster rule on a large cluster, by windows. One sparse LDLᵀ of G − tol² I of the whole
/// cluster tests it (no negative pivot: σ_min ≥ tol, the same test as drop_cluster_points'
/// Cholesky); its negative pivots count the near-dependences and sit at rows next to each of them
/// (a near-null vector is local: it lives on the points and elements of two or three crowded rings).
/// Around each such row the rule runs on the rings whose centre lies within 3 R + 2 h_x: a window's
/// rows are some of the cluster's rows, so by interlacing whatever it finds dependent is nearly
/// dependent in the whole cluster too. Repeated until the whole cluster passes; when a sweep of the
/// windows drops nothing while the cluster still fails (a dependence wider than a window), the
/// rule runs on the whole cluster as for small ones. The whole-cluster eigen-work with 900 rings
/// (area fraction 20 %, clusters of 300+ rings) cost ≈ 0.6 s a step; the windows' choice of points
/// can differ from the whole cluster's, and tied points in different windows need not go together.
int drop_large_cluster_points(const mesh::Grid& grid, std::span<const char> fixed, RigidRings& rr,
                              const std::vector<int>& cluster_points, const std::vector<int>& elements,
                              const DivTable& div_table, double tol) {
  int dropped = 0;
  std::vector<int> rings;  // of the cluster, with a centre each
  std::vector<std::array<double, 2>> centre;
  double reach = 2 * grid.hx();
  for (int k : cluster_points) {
    const auto& p = rr.points[k];
    if (!rings.empty() && rings.back() == p.particle) continue;
    if (std::find(rings.begin(), rings.end(), p.particle) != rings.end()) continue;
    rings.push_back(p.particle);
    centre.push_back({p.x - p.rx, p.y - p.ry});
    reach = std::max(reach, 3 * rr.rings[p.particle].shape.radius + 2 * grid.hx());
  }
  const double period = grid.periodic_x() ? grid.length() : 0.0;
  for (;;) {
    std::vector<int> act;
    for (int k : cluster_points)
      if (rr.points[k].active) act.push_back(k);
    if (act.empty()) return dropped;
    const ClusterRows cr = cluster_rows(grid, fixed, rr, act, elements, div_table);
    std::vector<Eigen::Index> all(act.size());
    for (std::size_t r = 0; r < act.size(); ++r) all[r] = static_cast<Eigen::Index>(r);
    const Eigen::SparseMatrix<double> G = cluster_gram(cr, all);
    const Eigen::Index m = G.rows(), np = static_cast<Eigen::Index>(act.size());
    auto whole = [&] {
      return dropped + drop_cluster_points(grid, fixed, rr, act, elements, div_table, tol);
    };
    if (m > cr.n_cols) return whole();  // more rows than columns: dependent whatever the points
    Eigen::SparseMatrix<double> I(m, m);
    I.setIdentity();
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(G - tol * tol * I);
    if (ldlt.info() != Eigen::Success) return whole();
    // the rows (original numbering) of the negative pivots, as places
    std::vector<std::array<double, 2>> hints;
    const auto& perm = ldlt.permutationPinv().indices();
    for (Eigen::Index i = 0; i < m; ++i) {
      if (ldlt.vectorD()(i) > 0) continue;
      const Eigen::Index row = perm(i);
      if (row < 2 * np) {
        const auto& p = rr.points[act[row / 2]];
        hints.push_back({p.x, p.y});
      } else {
        hints.push_back(grid.element_center(elements[static_cast<std::size_t>((row - 2 * np) / 3)]));
      }
    }
    if (hints.empty()) return dropped;
    std::sort(hints.begin(), hints.end());
    std::vector<std::vector<int>> windows;  // ring sets, each once
    for (const auto& h : hints) {
      std::vector<int> w;
      for (std::size_t r = 0; r < rings.size(); ++r)
        if (particles::separation(h, centre[r], period).distance <= reach) w.push_back(rings[r]);
      std::sort(w.begin(), w.end());
      if (!w.empty() && std::find(windows.begin(), windows.end(), w) == windows.end()) windows.push_back(w);
    }
    int in_sweep = 0;
    for (const auto& w : windows) {
      std::vector<int> pts;
      for (int k : act)
        if (rr.points[k].active && std::binary_search(w.begin(), w.end(), rr.points[k].particle))
          pts.push_back(k);
      if (!pts.empty())
        in_sweep += drop_cluster_points(grid, fixed, rr, pts, elements_of(grid, rr, pts), div_table, tol);
    }
    if (in_sweep == 0) return whole();
    dropped += in_sweep;
  }
}

/// The fewest points the cluster rule (with tolerance tol) keeps of a ring of this shape with these
/// point offsets lying alone in the grid's interior, over a 12 × 12 lattice of centres in one
/// element of the middle column and row j; -1 when such a ring does not fit in the grid. With
/// first_drop, stops at the first centre where a point goes.
int fewest_kept_alone(const mesh::Grid& grid, const particles::Circle& shape,
                      std::span<const std::array<double, 2>> offsets, const DivTable& div, double tol,
                      bool first_drop, int j) {
  const double inset = least_inset(shape, offsets);
  const int m = static_cast<int>(offsets.size());
  int fewest = m;
  const std::vector<char> fixed(2 * static_cast<std::size_t>(grid.n_q2_nodes()), 0);
  const double x0 = grid.hx() * (grid.nx() / 2), y0 = grid.y_edge(j), hy = grid.hy(j);
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 12; ++b) {
      RigidRings one;
      one.rings.resize(1);
      one.rings[0].n_points = m;
      one.rings[0].shape = shape;
      one.rings[0].inset = inset;
      std::vector<int> pts;
      for (int k = 0; k < m; ++k) {
        RingPoint pt;
        pt.rx = offsets[k][0], pt.ry = offsets[k][1];
        pt.x = x0 + (a + 0.5) / 12 * grid.hx() + pt.rx;
        pt.y = y0 + (b + 0.5) / 12 * hy + pt.ry;
        if (!grid.contains(pt.x, pt.y) || (grid.periodic_x() && (pt.x < 0 || pt.x > grid.length())))
          return -1;
        one.points.push_back(pt);
        pts.push_back(k);
      }
      fewest = std::min(
          fewest, m - drop_cluster_points(grid, fixed, one, pts, elements_of(grid, one, pts), div, tol));
      if (first_drop && fewest < m) return fewest;
    }
  return fewest;
}

/// Whether a ring with these offsets, alone in its elements and away from fixed dofs, passes the
/// cluster rule wherever its centre lies in an element: checked on the 12 × 12 lattice with three
/// times the tolerance as margin. A heuristic, not a proof: σ_min is only piecewise smooth in the
/// centre (the element set jumps when a point crosses a grid line), but for 16 points on R = h it
/// measures ≥ 0.075 over 200 random centres against the tolerance 0.01. Memoised per grid spacing
/// and ring shape, so the rule costs nothing for isolated rings (measured 0.3 s per step for 450
/// rings when each was tested). On graded rows the answer depends on the rows around the ring: the
/// lattice lies in the row of the ring's centre, memoised per the heights of the rows it can reach.
bool isolated_ring_always_passes(const mesh::Grid& grid, const RigidRings& rr, const Ring& ring,
                                 const DivTable& div) {
  struct Key {
    double hx;
    std::vector<double> rows;  // uniform: {h_y}; graded: the heights of the rows within reach
    particles::Circle shape;
    double inset;
    std::vector<std::array<double, 2>> offsets;
    bool operator==(const Key&) const = default;
  };
  static std::vector<std::pair<Key, bool>> memo;
  int j = grid.ny() / 2;
  Key key{grid.hx(), {grid.hy(0)}, ring.shape, ring.inset, {}};
  if (grid.graded()) {
    const RingPoint& p = rr.points[ring.first_point];
    j = grid.row_of(p.y - p.ry);
    const double reach = ring.shape.half_extent()[1] + grid.hy_max();
    const int j0 = grid.row_floor(grid.y_edge(j) - reach), j1 = grid.row_floor(grid.y_edge(j + 1) + reach);
    key.rows.clear();
    for (int k = j0; k <= j1; ++k) key.rows.push_back(k >= 0 && k < grid.ny() ? grid.hy(k) : -1.0);
  }
  for (int k = 0; k < ring.n_points; ++k)
    key.offsets.push_back({rr.points[ring.first_point + k].rx, rr.points[ring.first_point + k].ry});
  for (const auto& m : memo)
    if (m.first == key) return m.second;
  const bool safe = fewest_kept_alone(grid, ring.shape, key.offsets, div, 3 * cluster_rank_tolerance, true,
                                      j) == ring.n_points;
  memo.emplace_back(std::move(key), safe);
  return safe;
}

enum class ClusterRule { automatic, whole };

/// The cluster rule of drop_redundant_points on the active points of rr (adds to rr.dropped_points):
/// automatic takes the windowed rule for large clusters, whole the whole-cluster rule for every one.
void apply_cluster_rule(const mesh::Grid& grid, const VelocityConstraints& bc, RigidRings& rr,
                        ClusterRule rule) {
  // the cluster rule: rings whose elements (elements_of) share a Q2 node form a cluster; points in
  // different elements share the nodes of common edges, so per-element independence is not enough
  const int nr = static_cast<int>(rr.rings.size());
  std::vector<int> parent(nr);
  for (int i = 0; i < nr; ++i) parent[i] = i;
  std::vector<std::vector<int>> ring_points(nr);
  for (int k = 0; k < static_cast<int>(rr.points.size()); ++k)
    if (rr.points[k].active) ring_points[rr.points[k].particle].push_back(k);
  std::vector<std::vector<int>> ring_elements(nr);
  std::unordered_map<int, int> node_ring;  // Q2 node -> a ring whose elements hold it
  for (int i = 0; i < nr; ++i) {
    if (ring_points[i].empty()) continue;
    ring_elements[i] = elements_of(grid, rr, ring_points[i]);
    for (int e : ring_elements[i])
      for (int n : grid.element_q2_nodes(e)) {
        const auto [it, fresh] = node_ring.emplace(n, i);
        if (!fresh) {
          const int a = find_root(parent, it->second), b = find_root(parent, i);
          if (a != b) parent[b] = a;
        }
      }
  }
  std::unordered_map<int, std::vector<int>> cluster_points;
  std::vector<int> cluster_size(nr, 0);
  for (int i = 0; i < nr; ++i)
    if (!ring_points[i].empty()) ++cluster_size[find_root(parent, i)];
  for (int k = 0; k < static_cast<int>(rr.points.size()); ++k)
    if (rr.points[k].active) cluster_points[find_root(parent, rr.points[k].particle)].push_back(k);
  const auto div = element_div_table(grid);
  struct Work {
    const std::vector<int>* points;
    std::vector<int> elements;
    std::size_t rows;
  };
  std::vector<Work> work;  // the clusters the rule has to look at
  for (auto& entry : cluster_points) {
    auto elements =
        cluster_size[entry.first] == 1 ? ring_elements[entry.first] : elements_of(grid, rr, entry.second);
    if (cluster_size[entry.first] == 1) {  // an isolated ring away from fixed dofs: known to pass
      const Ring& ring = rr.rings[entry.first];
      bool touches_fixed = ring.n_points != static_cast<int>(entry.second.size());
      for (int e : elements)
        for (int n : grid.element_q2_nodes(e))
          touches_fixed = touches_fixed || bc.fixed[2 * n] || bc.fixed[2 * n + 1];
      if (!touches_fixed && isolated_ring_always_passes(grid, rr, ring, div)) continue;
    }
    const std::size_t rows = 2 * entry.second.size() + 3 * elements.size();
    work.push_back({&entry.second, std::move(elements), rows});
  }
  // Clusters share no point and no element: each is decided on its own, the same whatever the order.
  // Two threads when we may use two cores (the solver's worker waits meanwhile), the largest
  // clusters first, each thread taking the next one left.
  std::sort(work.begin(), work.end(), [](const Work& a, const Work& b) { return a.rows > b.rows; });
  std::atomic<std::size_t> next{0};
  auto run = [&](int& dropped, int& windowed) {
    for (std::size_t w = next++; w < work.size(); w = next++) {
      const bool large =
          rule == ClusterRule::automatic && work[w].rows > static_cast<std::size_t>(large_cluster_rows);
      windowed += large;
      dropped += large ? drop_large_cluster_points(grid, bc.fixed, rr, *work[w].points, work[w].elements, div,
                                                   cluster_rank_tolerance)
                       : drop_cluster_points(grid, bc.fixed, rr, *work[w].points, work[w].elements, div,
                                             cluster_rank_tolerance);
    }
  };
  int dropped[2] = {0, 0}, windowed[2] = {0, 0};
  if (linalg::thread_count() >= 2 && work.size() >= 2) {
    std::thread other([&] { run(dropped[1], windowed[1]); });
    run(dropped[0], windowed[0]);
    other.join();
  } else {
    run(dropped[0], windowed[0]);
  }
  rr.dropped_points += dropped[0] + dropped[1];
  rr.windowed_clusters += windowed[0] + windowed[1];
}

}  // namespace

void drop_redundant_points(const mesh::Grid& grid, const VelocityConstraints& bc, RigidRings& rr) {
  rr.points_outside = rr.dropped_points = rr.windowed_clusters = 0;
  std::unordered_map<int, std::vector<int>> by_element;
  for (int k = 0; k < static_cast<int>(rr.points.size()); ++k) {
    auto& pt = rr.points[k];
    pt.active = grid.contains(pt.x, pt.y);
    if (!pt.active) {
      ++rr.points_outside;
      continue;
    }
    const auto loc = grid.locate(pt.x, pt.y);
    by_element[grid.element(loc.i, loc.j)].push_back(k);
  }
  for (auto& entry : by_element) {  // (no structured binding: clang 14 cannot capture one in a lambda)
    const int e = entry.first;
    const std::vector<int>& pts = entry.second;
    const auto nodes = grid.element_q2_nodes(e);
    // crowding key per point: distance to the nearest point of another ring in this element,
    // else to the nearer wall
    auto key = [&](int k) {
      const auto& p = rr.points[k];
      double d = std::min(p.y, grid.height() - p.y);
      for (int j : pts)
        if (rr.points[j].active && rr.points[j].particle != p.particle)
          d = std::min(d, std::hypot(rr.points[j].x - p.x, rr.points[j].y - p.y));
      return d;
    };
    for (;;) {
      std::vector<int> act;
      for (int k : pts)
        if (rr.points[k].active) act.push_back(k);
      if (act.empty()) break;
      bool deficient = false;
      for (int c = 0; c < 2 && !deficient; ++c) {
        if (act.size() > 9) {
          deficient = true;
          break;
        }
        Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor, 9, 9> P(
            static_cast<Eigen::Index>(act.size()), 9);
        double row_max = 0;
        for (std::size_t r = 0; r < act.size(); ++r) {
          const auto loc = grid.locate(rr.points[act[r]].x, rr.points[act[r]].y);
          const auto N = fe::Q2::values(loc.xi, loc.eta);
          double full = 0;
          for (int a = 0; a < 9; ++a) {
            P(static_cast<Eigen::Index>(r), a) = bc.fixed[2 * nodes[a] + c] ? 0.0 : N[a];
            full += N[a] * N[a];
          }
          row_max = std::max(row_max, std::sqrt(full));
        }
        // σ_min(P) < tol · row_max exactly when P Pᵀ − (tol · row_max)² I is not positive definite
        // (at most 9 rows): a Cholesky of at most 9 × 9 instead of an SVD (≈ 0.04 s per step for
        // the ≈ 2 000 elements holding points on bench-450)
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 9, 9> G = P * P.transpose();
        G.diagonal().array() -= (rank_tolerance * row_max) * (rank_tolerance * row_max);
        deficient = G.llt().info() != Eigen::Success;
      }
      if (!deficient) break;
      double kmin = std::numeric_limits<double>::infinity();
      for (int k : act) kmin = std::min(kmin, key(k));
      std::vector<int> drop;
      for (int k : act)
        if (key(k) <= kmin * (1 + 1e-9) + 1e-14) drop.push_back(k);
      for (int k : drop) {
        rr.points[k].active = false;
        ++rr.dropped_points;
      }
    }
  }

  apply_cluster_rule(grid, bc, rr, ClusterRule::automatic);
}

int cluster_rule_would_drop(const mesh::Grid& grid, const VelocityConstraints& bc, const RigidRings& rr) {
  RigidRings copy = rr;
  copy.dropped_points = 0;
  apply_cluster_rule(grid, bc, copy, ClusterRule::whole);
  return copy.dropped_points;
}

std::vector<std::array<double, 2>> ring_offsets(const mesh::Grid& grid, const particles::Circle& shape, int m,
                                                double alpha, double y_centre) {
  std::vector<std::array<double, 2>> offsets;
  offsets.reserve(m);
  const double inset_x = alpha * grid.hx();
  for (int k = 0; k < m; ++k) {
    const double y_on_circle = y_centre + shape.boundary_point(m, k)[1];
    const double hy = grid.hy(grid.row_of(y_on_circle));
    // square elements: the one inset of x exactly (the rings of uniform square meshes unchanged)
    const double inset_y = hy == grid.hx() ? inset_x : alpha * hy;
    offsets.push_back(shape.boundary_point(m, k, inset_x, inset_y));
  }
  return offsets;
}

double least_inset(const particles::Circle& shape, std::span<const std::array<double, 2>> offsets) {
  double r = 0;
  for (const auto& o : offsets) r = std::max(r, std::hypot(o[0], o[1]));
  return offsets.empty() ? 0.0 : shape.radius - r;
}

int points_kept_alone(const mesh::Grid& grid, const particles::Circle& shape, int n_points, double alpha) {
  const auto div = element_div_table(grid);
  auto offsets_in_row = [&](int j) {
    return ring_offsets(grid, shape, n_points, alpha, grid.y_edge(j) + 0.5 * grid.hy(j));
  };
  if (!grid.graded())
    return fewest_kept_alone(grid, shape, offsets_in_row(grid.ny() / 2), div, cluster_rank_tolerance, false,
                             grid.ny() / 2);
  // graded: the fewest over the rows of the lower half (the upper half mirrors it) where the ring fits
  int fewest = -1;
  for (int j = 0; j <= (grid.ny() - 1) / 2; ++j) {
    const int kept = fewest_kept_alone(grid, shape, offsets_in_row(j), div, cluster_rank_tolerance, false, j);
    if (kept >= 0) fewest = fewest < 0 ? kept : std::min(fewest, kept);
  }
  return fewest;
}

}  // namespace moldfill::stokes
