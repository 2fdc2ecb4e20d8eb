#include "io/csv.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "io/output_dir.h"

namespace moldfill::io {

std::string format_csv_double(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

CsvCell::CsvCell(double v) : text_(format_csv_double(v)) {}
CsvCell::CsvCell(int v) : text_(std::to_string(v)) {}
CsvCell::CsvCell(long v) : text_(std::to_string(v)) {}
CsvCell::CsvCell(long long v) : text_(std::to_string(v)) {}
CsvCell::CsvCell(unsigned v) : text_(std::to_string(v)) {}
CsvCell::CsvCell(std::string s) : text_(std::move(s)) {}
CsvCell::CsvCell(const char* s) : text_(s) {}

CsvWriter::CsvWriter(std::string path, std::vector<std::string> columns, bool append)
    : path_(std::move(path)), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::logic_error("CsvWriter: no columns for " + path_);
  record_output(path_);
  file_ = std::fopen(path_.c_str(), append ? "ab" : "wb");
  if (!file_) throw std::runtime_error("cannot open '" + path_ + "' for writing: " + std::strerror(errno));
  std::fseek(file_, 0, SEEK_END);
  if (std::ftell(file_) == 0) {
    std::string header;
    for (std::size_t k = 0; k < columns_.size(); ++k) header += (k ? "," : "") + columns_[k];
    header += '\n';
    std::fwrite(header.data(), 1, header.size(), file_);
    flush();
  }
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

CsvWriter::CsvWriter(CsvWriter&& o) noexcept
    : path_(std::move(o.path_)), columns_(std::move(o.columns_)), file_(std::exchange(o.file_, nullptr)) {}

CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    if (file_) std::fclose(file_);
    path_ = std::move(o.path_);
    columns_ = std::move(o.columns_);
    file_ = std::exchange(o.file_, nullptr);
  }
  return *this;
}

void CsvWriter::row(std::initializer_list<CsvCell> cells) { write_row(cells.begin(), cells.end()); }
void CsvWriter::row(const std::vector<CsvCell>& cells) {
  write_row(cells.data(), cells.data() + cells.size());
}

void CsvWriter::write_row(const CsvCell* begin, const CsvCell* end) {
  if (static_cast<std::size_t>(end - begin) != columns_.size())
    throw std::logic_error("CsvWriter: row of " + std::to_string(end - begin) + " cells for " +
                           std::to_string(columns_.size()) + " columns in " + path_);
  std::string line;
  for (const CsvCell* c = begin; c != end; ++c) {
    if (c != begin) line += ',';
    line += c->text();
  }
  line += '\n';
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size())
    throw std::runtime_error("write to '" + path_ + "' failed: " + std::strerror(errno));
}

void CsvWriter::flush() {
  if (file_ && std::fflush(file_) != 0)
    throw std::runtime_error("flush of '" + path_ + "' failed: " + std::strerror(errno));
}

void drop_csv_rows_from(const std::string& path, int column, double threshold) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;
  std::string kept, line;
  bool header = true;
  std::size_t n_fields = 0;
  while (std::getline(in, line)) {
    if (header) {
      kept += line + '\n';
      header = false;
      n_fields = 1 + std::count(line.begin(), line.end(), ',');
      continue;
    }
    // a row torn by a killed run: the last line without its newline, or a wrong field count
    if (in.eof() || 1 + static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) != n_fields)
      continue;
    std::size_t start = 0;
    for (int k = 0; k < column && start != std::string::npos; ++k) {
      start = line.find(',', start);
      if (start != std::string::npos) ++start;
    }
    if (start == std::string::npos) continue;  // malformed (e.g. a torn last line): drop it
    const double value = std::strtod(line.c_str() + start, nullptr);
    if (value < threshold) kept += line + '\n';
  }
  in.close();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << kept;
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace moldfill::io
