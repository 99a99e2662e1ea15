#include "core/io/csv_table.hpp"

#include <charconv>
#include <cmath>

#include "core/io/input_error.hpp"
#include "core/io/input_file.hpp"

namespace hrcscan {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  return parse(read_input_file(path, "CSV file"), path.string());
}

CsvTable CsvTable::parse(std::string_view text, std::string name) {
  CsvTable table;
  table.name_ = std::move(name);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (trim(line).empty() || trim(line).front() == '#') continue;
    auto cells = split(line);
    if (!have_header) {
      table.header_ = std::move(cells);
      for (std::size_t i = 0; i < table.header_.size(); ++i) {
        if (table.header_[i].empty())
          throw InputError(table.name_ + ":" + std::to_string(line_no), "empty column name in header");
        if (!table.index_.emplace(table.header_[i], i).second)
          throw InputError(table.name_ + ":" + std::to_string(line_no),
                           "column '" + table.header_[i] + "' appears twice in header");
      }
      have_header = true;
      continue;
    }
    if (cells.size() != table.header_.size())
      throw InputError(table.name_ + ":" + std::to_string(line_no), "expected " + std::to_string(table.header_.size()) +
                                                                        " cells, got " + std::to_string(cells.size()));
    table.cells_.push_back(std::move(cells));
    table.lines_.push_back(line_no);
  }
  if (!have_header) throw InputError(table.name_, "empty file: expected a header row");
  if (table.cells_.empty()) throw InputError(table.name_, "no data rows after the header");
  return table;
}

bool CsvTable::has(std::string_view column) const { return index_.count(std::string(column)) != 0; }

void CsvTable::require(const std::vector<std::string>& columns) const {
  std::string missing;
  for (const auto& c : columns)
    if (!has(c)) missing += (missing.empty() ? "" : ", ") + c;
  if (!missing.empty()) throw InputError(name_, "missing column(s): " + missing);
}

std::size_t CsvTable::index(std::string_view column) const {
  const auto it = index_.find(std::string(column));
  if (it == index_.end()) throw InputError(name_, "missing column: " + std::string(column));
  return it->second;
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& cell = cells_[row][col];
  double value = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (!cell.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (cell.empty() || ec != std::errc() || ptr != last) {
    // from_chars does not take "nan"/"inf" in every spelling; accept the usual ones.
    if (cell == "nan" || cell == "NaN" || cell == "-nan") return std::nan("");
    if (cell == "inf" || cell == "Inf") return INFINITY;
    if (cell == "-inf" || cell == "-Inf") return -INFINITY;
    throw InputError(name_ + ":" + std::to_string(lines_[row]),
                     "column '" + header_[col] + "': expected a number, got '" + cell + "'");
  }
  return value;
}

std::string format_double(double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

}  // namespace hrcscan
