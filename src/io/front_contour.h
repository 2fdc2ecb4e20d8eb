// The φ = 0.5 contour of figures/front_contours.csv (`t,x0,y0,x1,y1`, written by OutputWriter at
// every output time): marching squares on the nodal φ of the .vtu lattice.
#pragma once

#include <vector>

namespace moldfill::io {

struct Segment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Segments of the level contour of the lattice field f (n_cols × n_rows, point I + n_cols·J,
/// spacing dx, dy) by marching squares; saddles resolved by the cell mean.
std::vector<Segment> level_contour(const std::vector<double>& f, int n_cols, int n_rows, double dx, double dy,
                                   double level = 0.5);
/// The same on a lattice of rows at ys (n_rows increasing values: graded rows).
std::vector<Segment> level_contour(const std::vector<double>& f, int n_cols, double dx,
                                   const std::vector<double>& ys, double level = 0.5);

}  // namespace moldfill::io
