// ParaView output of the flow on the grid (docs/method.md §5: fields.pvd + fields/*.vtu).
//
// The .vtu is an UnstructuredGrid of VTK_BIQUADRATIC_QUAD cells (type 28) whose points are the
// Q2 nodes, so the Q2 velocity is written without loss. VTK's node order for type 28 against
// our local Q2 order (fe/Elements.h):
//
//      3 ---- 6 ---- 2          ours:  6 ---- 7 ---- 8
//      |             |                 |             |
//      7      8      5                 3      4      5
//      |             |                 |             |
//      0 ---- 4 ---- 1                 0 ---- 1 ---- 2
//
// i.e. corners counter-clockwise, then mid-edges bottom, right, top, left, then the centre.
// Points are the unwrapped (2nx+1)×(2ny+1) lattice, point index I + (2nx+1)·J; with periodic_x
// column 2nx duplicates column 0's data so that the picture is not wrapped.
//
// Point data (all at the Q2 nodes):
//   velocity            (u, v, 0)
//   perturbed_velocity  (u − U, v, 0), U = filling inlet velocity (0 without filling)
//   pressure            P1disc, discontinuous: mean of the traces of the elements at the node
//   shear_rate          γ̇, discontinuous: evaluated in each element at the node, then averaged
//   viscosity           η* = mixture(η_f(γ̇_e), η_air, φ_e) per element at the node, then averaged
//   phi                 (only when State::phi is non-empty) Q1disc: mean of the traces
//   temperature         (only with thermal) θ, Q1disc: mean of the traces
// "Averaged" = arithmetic mean over the elements sharing the node (1, 2 or 4; across the
// periodic seam too). Cell data: pressure_mean = the element's constant P1disc dof (its mean).
// Field data: TimeValue (t), CYCLE (step), CaseName (string).
//
// Encoding: binary, appended raw (VTK's own default layout without compression): one UInt64
// byte count before each array, little/big endian as the host, Float64 data, Int64 connectivity.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "mesh/Grid.h"
#include "sim/Case.h"
#include "sim/State.h"

namespace moldfill::io {

/// Fields at the unwrapped Q2 lattice, point index I + n_cols·J (n_cols = 2nx+1, n_rows = 2ny+1).
struct NodalFields {
  int n_cols = 0, n_rows = 0;
  std::vector<double> u, v, pressure, shear_rate, viscosity;
  /// Empty when State::phi is empty.
  std::vector<double> phi;
  /// θ (mean of the traces, as φ); empty without thermal.
  std::vector<double> temperature;
  /// The rows' y on graded rows (n_rows values), empty on uniform rows.
  std::vector<double> ys;
  int n_points() const { return n_cols * n_rows; }
};

/// The nodal fields written to the .vtu (averages of element traces as described above).
NodalFields nodal_fields(const sim::Case& c, const mesh::Grid& grid, const sim::State& s);

/// Writes the .vtu of state s to path (through a temporary file renamed into place).
/// @throws std::runtime_error when the file cannot be written.
void write_fields_vtu(const std::string& path, const sim::Case& c, const mesh::Grid& grid,
                      const sim::State& s);

/// A .pvd collection (ParaView's time series), rewritten whole at each add().
class PvdCollection {
 public:
  struct Entry {
    double t = 0;
    std::string file;  // relative to the .pvd's directory
  };
  /// @param[in] path  the .pvd file; if it exists and append is true its entries are read back
  ///                  (a restart continues the series), otherwise the series starts empty.
  explicit PvdCollection(std::string path, bool append = false);
  /// Adds (or replaces, same file name) an entry, drops entries with a later time, and rewrites
  /// the .pvd through a temporary file renamed into place, so the file is always valid.
  void add(double t, const std::string& file);
  /// Drops the entries with t >= threshold and deletes their files (a restart redoes them);
  /// rewrites the .pvd if anything was dropped.
  void drop_from(double threshold);
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  void write() const;
  std::string path_;
  std::vector<Entry> entries_;
};

/// Writes text to path via path + ".tmp" and a rename (atomic on POSIX).
void write_file_atomically(const std::string& path, const std::string& text);
/// The whole file at path.
/// @throws std::runtime_error when it cannot be opened.
std::string read_file(const std::string& path);

/// The XML of a .vtu or .vtp in the layout above: a VTKFile holding one dataset (UnstructuredGrid,
/// PolyData) with the field data TimeValue, CYCLE and CaseName and one Piece, whose data arrays are
/// appended raw (a UInt64 byte count before each array's bytes).
class VtkXmlFile {
 public:
  /// Starts the file: the header, the dataset, its field data and the opening tag of the Piece
  /// with the given attributes (NumberOfPoints="…" and the like).
  VtkXmlFile(std::string dataset_type, double t, int step, const std::string& case_name,
             const std::string& piece_attributes);
  /// A line of the piece's XML as given (a section's opening or closing tag), indented.
  void tag(const std::string& tag);
  /// A DataArray of the appended block: VTK type from T (Float64, Int64, Int32, UInt8), no Name
  /// when name is empty.
  template <class T>
  void data_array(const std::string& name, int n_components, const std::vector<T>& data);
  /// The Points section: coordinates (x, y, z) per point.
  void points(const std::vector<double>& xyz);
  /// Closes the piece and the dataset, adds the appended block and writes the file to path
  /// (write_file_atomically).
  void write(const std::string& path) const;

 private:
  void add_array(const char* type, const std::string& name, int n_components, const void* data,
                 std::uint64_t n_bytes);
  std::string dataset_type_, xml_, appended_;
};

template <class T>
void VtkXmlFile::data_array(const std::string& name, int n_components, const std::vector<T>& data) {
  const char* type = nullptr;
  if constexpr (std::is_same_v<T, double>)
    type = "Float64";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    type = "Int64";
  else if constexpr (std::is_same_v<T, std::int32_t>)
    type = "Int32";
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    type = "UInt8";
  else
    static_assert(std::is_same_v<T, double>, "no VTK type for this element type");
  add_array(type, name, n_components, data.data(), data.size() * sizeof(T));
}

}  // namespace moldfill::io
