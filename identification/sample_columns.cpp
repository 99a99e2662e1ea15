#include "identification/sample_columns.hpp"

#include <cmath>
#include <string>

#include "core/io/input_error.hpp"

namespace hrcscan::identification {

double finite_cell(const CsvTable& table, std::size_t row, std::size_t column) {
  const double value = table.number(row, column);
  if (!std::isfinite(value))
    throw InputError(
        table.name() + ":" + std::to_string(table.line(row)),
        "column '" + table.header()[column] + "': expected a finite number, got '" + table.text(row, column) + "'");
  return value;
}

Quat unit_quaternion_cell(const CsvTable& table, std::size_t row, const std::size_t (&columns)[4]) {
  const Quat q(finite_cell(table, row, columns[0]), finite_cell(table, row, columns[1]),
               finite_cell(table, row, columns[2]), finite_cell(table, row, columns[3]));
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
    throw InputError(table.name() + ":" + std::to_string(table.line(row)),
                     "columns 'qw,qx,qy,qz': quaternion norm " + format_double(norm) +
                         " is not 1 (expected a unit quaternion within " + format_double(kQuaternionNormTolerance) +
                         ")");
  return q.normalized();
}

Wrench wrench_cells(const CsvTable& table, std::size_t row, const std::size_t (&columns)[6]) {
  Wrench w;
  for (int i = 0; i < 3; ++i) {
    w.force[i] = finite_cell(table, row, columns[i]);
    w.torque[i] = finite_cell(table, row, columns[3 + i]);
  }
  return w;
}

}  // namespace hrcscan::identification
