// A small CSV appender for the run's tables (log.csv, probes.csv, ...; docs/method.md §5).
//
// The header is written once (when the file is new or empty), rows are written whole, one
// fwrite each, and reach the disk at flush(). Numbers: doubles as "%.10g" (ten significant
// digits: readable, and enough for every consumer of these tables; the fields and checkpoints
// carry full precision), integers exactly. Output is deterministic, so a restarted run can
// reproduce the uninterrupted run's files byte for byte.
#pragma once

#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

namespace moldfill::io {

/// One CSV cell, formatted when constructed.
class CsvCell {
 public:
  CsvCell(double v);
  CsvCell(int v);
  CsvCell(long v);
  CsvCell(long long v);
  CsvCell(unsigned v);
  CsvCell(std::string s);
  CsvCell(const char* s);
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

/// "%.10g" of v (the format of every double in the CSV files).
std::string format_csv_double(double v);

class CsvWriter {
 public:
  /// Opens path; truncates it unless append is true. The header line (columns joined by ',') is
  /// written when the file is then empty. Throws std::runtime_error when it cannot be opened.
  CsvWriter(std::string path, std::vector<std::string> columns, bool append = false);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&&) noexcept;
  CsvWriter& operator=(CsvWriter&&) noexcept;

  /// Writes one row; throws std::logic_error unless it has exactly one cell per column.
  void row(std::initializer_list<CsvCell> cells);
  void row(const std::vector<CsvCell>& cells);
  /// Pushes the buffered rows to the file (fflush).
  void flush();

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void write_row(const CsvCell* begin, const CsvCell* end);
  std::string path_;
  std::vector<std::string> columns_;
  std::FILE* file_ = nullptr;
};

/// For a restart: removes the data rows of the CSV file at path whose value in column `column`
/// (0-based) is >= threshold, keeping the header and the rows before. No-op if the file is absent.
/// Rows torn by a killed run (a last line without its newline, a field count other than the
/// header's) are dropped too.
void drop_csv_rows_from(const std::string& path, int column, double threshold);

}  // namespace moldfill::io
