#include "stokes/NestedDissection.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace moldfill::stokes {

namespace {

struct TopSplit {
  int n_first = 0, n_second = 0;  ///< sizes of the order's two top-level halves
  std::vector<int> adjacent;      ///< the elements next to the top separator, alternately each side
};

// Geometric nested dissection of the regular grid, with the saddle-point structure in mind.
// A subdomain of elements is cut in two across its longer side by a line of Q2 nodes (the
// separator), recursively down to single elements. Pivot order: each element's interior (its
// centre node, then the pressure moments ψ_x, ψ_y, which couple to the centre node: an invertible
// 4 × 4 block), then up the tree each separator's velocity dofs followed by the zero-diagonal dofs
// that couple to them: the mean pressure ψ_1 and the multipliers λ_k of the elements next to it,
// and the (U, V, ω) of the rings whose points straddle it. Every zero-diagonal pivot thus comes
// after velocity dofs it couples to, so MUMPS meets few zero pivots (few delayed pivots), and the
// fronts are the few large, dense ones of nested dissection (good BLAS-3 rates).
std::vector<int> dissection(const DofLayout& dofs, const RigidRings* rr, TopSplit* top_split) {
  const mesh::Grid& grid = *dofs.grid;
  const int n_u = 2 * grid.n_q2_nodes();
  std::vector<int> order;
  order.reserve(dofs.n_total);
  // points by element, rings by their element bounding box
  const int n_el = grid.n_elements();
  std::vector<int> pt_start(n_el + 1, 0), pt_list;
  struct Box {
    int i0, i1, j0, j1;
    std::vector<int> rings;  // one ring, or free rings that lubrication couples (their union box)
  };
  std::vector<Box> boxes;
  if (rr) {
    for (int e : dofs.point_element)
      if (e >= 0) ++pt_start[e + 1];
    for (int e = 0; e < n_el; ++e) pt_start[e + 1] += pt_start[e];
    pt_list.resize(pt_start[n_el]);
    std::vector<int> fill(pt_start.begin(), pt_start.end() - 1);
    for (std::size_t k = 0; k < dofs.point_element.size(); ++k)
      if (dofs.point_element[k] >= 0) pt_list[fill[dofs.point_element[k]]++] = static_cast<int>(k);
    // free rings that a lubrication link couples are one group: their (U, V, ω) go together, at the
    // separator their union box straddles (so the two halves of the top split never couple)
    const int nr = static_cast<int>(rr->rings.size());
    std::vector<int> group(nr);
    for (int i = 0; i < nr; ++i) group[i] = i;
    auto root = [&](int i) {
      while (group[i] != i) i = group[i] = group[group[i]];
      return i;
    };
    for (const LubricationLink& l : rr->lubrication)
      if (l.b >= 0 && dofs.ring_dof[l.a] >= 0 && dofs.ring_dof[l.b] >= 0) {
        const int a = root(l.a), b = root(l.b);
        if (a != b) group[std::max(a, b)] = std::min(a, b);
      }
    std::vector<int> box_of(nr, -1);
    for (int i = 0; i < nr; ++i) {
      if (dofs.ring_dof[i] < 0) continue;
      Box b{grid.nx(), -1, grid.ny(), -1, {i}};
      const Ring& r = rr->rings[i];
      for (int k = r.first_point; k < r.first_point + r.n_points; ++k) {
        const int e = dofs.point_element[k];
        if (e < 0) continue;
        b.i0 = std::min(b.i0, grid.element_i(e)), b.i1 = std::max(b.i1, grid.element_i(e));
        b.j0 = std::min(b.j0, grid.element_j(e)), b.j1 = std::max(b.j1, grid.element_j(e));
      }
      if (b.i1 < 0) b = {0, grid.nx() - 1, 0, grid.ny() - 1, {i}};
      int& k = box_of[root(i)];
      if (k < 0) {
        k = static_cast<int>(boxes.size());
        boxes.push_back(std::move(b));
      } else {
        Box& u = boxes[k];
        u.i0 = std::min(u.i0, b.i0), u.i1 = std::max(u.i1, b.i1);
        u.j0 = std::min(u.j0, b.j0), u.j1 = std::max(u.j1, b.j1);
        u.rings.push_back(i);
      }
    }
  }
  auto emit_nodes = [&](int I0, int I1, int J0, int J1) {
    for (int J = J0; J <= J1; ++J)
      for (int I = I0; I <= I1; ++I) {
        const int n = grid.q2_node(I, J);
        order.push_back(2 * n), order.push_back(2 * n + 1);
      }
  };
  auto emit_zero_diagonal = [&](int e) {
    order.push_back(n_u + 3 * e);
    for (int q = pt_start[e]; q < pt_start[e + 1]; ++q)
      order.push_back(dofs.point_dof[pt_list[q]]), order.push_back(dofs.point_dof[pt_list[q]] + 1);
  };
  // elements [i0, i1) × [j0, j1), owning the nodes [I0, I1] × [J0, J1]; rings: boxes inside it
  // returns the rings inside a single element (smaller than it): their (U, V, ω) go after the
  // parent separator's zero-diagonal dofs, which include their points' multipliers
  auto rec = [&](auto&& self, int i0, int i1, int j0, int j1, int I0, int I1, int J0, int J1,
                 std::vector<Box> inside) -> std::vector<Box> {
    if (i1 - i0 == 1 && j1 - j0 == 1) {
      emit_nodes(I0, I1, J0, J1);
      const int e = grid.element(i0, j0);
      order.push_back(n_u + 3 * e + 1), order.push_back(n_u + 3 * e + 2);
      return inside;
    }
    // the longer side is cut (by length on uniform rows; on graded rows by the element count, the
    // separator's size: thin wall rows would otherwise always be cut across)
    const bool longer_x =
        grid.graded() ? i1 - i0 >= j1 - j0 : (i1 - i0) * grid.hx() >= (j1 - j0) * grid.hy(0);
    const bool cut_x = longer_x && i1 - i0 > 1 ? true : j1 - j0 == 1;
    const int k = cut_x ? (i0 + i1) / 2 : (j0 + j1) / 2;
    std::vector<Box> lo, hi, here;
    for (const Box& b : inside) {
      const int a0 = cut_x ? b.i0 : b.j0, a1 = cut_x ? b.i1 : b.j1;
      (a1 < k ? lo : a0 >= k ? hi : here).push_back(b);
    }
    const bool top = i0 == 0 && j0 == 0 && i1 == grid.nx() && j1 == grid.ny();
    std::size_t after_first = 0;
    std::vector<Box> small_lo, small_hi;
    if (cut_x) {
      small_lo = self(self, i0, k, j0, j1, I0, 2 * k - 1, J0, J1, std::move(lo));
      after_first = order.size();
      small_hi = self(self, k, i1, j0, j1, 2 * k + 1, I1, J0, J1, std::move(hi));
    } else {
      small_lo = self(self, i0, i1, j0, k, I0, I1, J0, 2 * k - 1, std::move(lo));
      after_first = order.size();
      small_hi = self(self, i0, i1, k, j1, I0, I1, 2 * k + 1, J1, std::move(hi));
    }
    here.insert(here.end(), small_lo.begin(), small_lo.end());
    here.insert(here.end(), small_hi.begin(), small_hi.end());
    // the two halves of the top level couple only through what follows (DirectSolver::set_domain_split)
    if (top && top_split) {
      top_split->n_first = static_cast<int>(after_first);
      top_split->n_second = static_cast<int>(order.size() - after_first);
      top_split->adjacent.clear();
      if (cut_x)
        for (int j = j0; j < j1; ++j)
          top_split->adjacent.push_back(grid.element(k - 1, j)),
              top_split->adjacent.push_back(grid.element(k, j));
      else
        for (int i = i0; i < i1; ++i)
          top_split->adjacent.push_back(grid.element(i, k - 1)),
              top_split->adjacent.push_back(grid.element(i, k));
    }
    if (cut_x)
      emit_nodes(2 * k, 2 * k, J0, J1);
    else
      emit_nodes(I0, I1, 2 * k, 2 * k);
    // zero-diagonal dofs of child leaves (single elements) next to this separator
    if (cut_x) {
      if (k - i0 == 1 && j1 - j0 == 1) emit_zero_diagonal(grid.element(i0, j0));
      if (i1 - k == 1 && j1 - j0 == 1) emit_zero_diagonal(grid.element(k, j0));
    } else {
      if (j1 - j0 >= 1 && k - j0 == 1 && i1 - i0 == 1) emit_zero_diagonal(grid.element(i0, j0));
      if (j1 - k == 1 && i1 - i0 == 1) emit_zero_diagonal(grid.element(i0, k));
    }
    for (const Box& b : here)
      for (int i : b.rings)
        for (int c = 0; c < 3; ++c) order.push_back(dofs.ring_dof[i] + c);
    return {};
  };
  const std::vector<Box> single =
      rec(rec, 0, grid.nx(), 0, grid.ny(), 0, grid.n_q2_cols() - 1, 0, grid.n_q2_rows() - 1, boxes);
  if (grid.nx() == 1 && grid.ny() == 1) emit_zero_diagonal(0);
  for (const Box& b : single)  // a 1 × 1 grid
    for (int i : b.rings)
      for (int c = 0; c < 3; ++c) order.push_back(dofs.ring_dof[i] + c);
  if (dofs.mu_dof >= 0) order.push_back(dofs.mu_dof);
  if (static_cast<int>(order.size()) != dofs.n_total)
    throw std::logic_error("nested_dissection: " + std::to_string(order.size()) + " pivots for " +
                           std::to_string(dofs.n_total) + " dofs");
  return order;
}

// Dofs of the two halves that must join the interface of the two-subdomain solver
// (DirectSolver::set_domain_split): one mean pressure ψ_1 of each half (a half enclosed by
// Dirichlet walls and the separator has a constant-pressure null space of its own) and the
// multipliers of the points in the elements next to the separator (their rows restricted to a
// half lose the separator's velocity weights and can vanish for a point near it), and the
// (U, V, ω) of those points' rings (else a ring could keep fewer than two multipliers in its half).
std::vector<int> interface_extras(const DofLayout& dofs, const TopSplit& split, const RigidRings* rr) {
  const mesh::Grid& grid = *dofs.grid;
  std::vector<int> extra;
  if (split.adjacent.size() < 2) return extra;
  extra.push_back(2 * grid.n_q2_nodes() + 3 * split.adjacent[0]);
  extra.push_back(2 * grid.n_q2_nodes() + 3 * split.adjacent[1]);
  if (!rr) return extra;
  std::vector<char> next_to(grid.n_elements(), 0), ring_added(rr->rings.size(), 0);
  for (int e : split.adjacent) next_to[e] = 1;
  for (std::size_t k = 0; k < dofs.point_element.size(); ++k)
    if (dofs.point_dof[k] >= 0 && dofs.point_element[k] >= 0 && next_to[dofs.point_element[k]]) {
      extra.push_back(dofs.point_dof[k]), extra.push_back(dofs.point_dof[k] + 1);
      const int i = rr->points[k].particle;
      if (!ring_added[i] && dofs.ring_dof[i] >= 0)
        for (int c = 0; c < 3; ++c) extra.push_back(dofs.ring_dof[i] + c);
      ring_added[i] = 1;
    }
  return extra;
}

}  // namespace

PivotOrder nested_dissection(const DofLayout& dofs, const RigidRings* rr) {
  PivotOrder p;
  TopSplit split;
  p.order = dissection(dofs, rr, &split);
  p.n_first = split.n_first, p.n_second = split.n_second;
  p.interface_extras = interface_extras(dofs, split, rr);
  return p;
}

}  // namespace moldfill::stokes
