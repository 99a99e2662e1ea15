#include "identification/calibration_samples.hpp"

#include <sstream>

#include "core/io/csv_table.hpp"
#include "identification/sample_columns.hpp"

namespace hrcscan::identification {
namespace {

CalibrationSamples from_table(const CsvTable& table) {
  table.require({"qw", "qx", "qy", "qz", "fx", "fy", "fz", "tx", "ty", "tz"});
  const std::size_t q[4] = {table.index("qw"), table.index("qx"), table.index("qy"), table.index("qz")};
  const std::size_t w[6] = {table.index("fx"), table.index("fy"), table.index("fz"),
                            table.index("tx"), table.index("ty"), table.index("tz")};
  CalibrationSamples out;
  out.name = table.name();
  out.samples.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r)
    out.samples.push_back({unit_quaternion_cell(table, r, q), wrench_cells(table, r, w)});
  return out;
}

}  // namespace

CalibrationSamples read_calibration_samples(const std::filesystem::path& path) {
  return from_table(CsvTable::read(path));
}

CalibrationSamples parse_calibration_samples(std::string_view text, const std::string& name) {
  return from_table(CsvTable::parse(text, name));
}

std::string calibration_samples_csv(const std::vector<CalibrationSample>& samples) {
  std::ostringstream o;
  o << "qw,qx,qy,qz,fx,fy,fz,tx,ty,tz\n";
  for (const auto& s : samples) {
    o << format_double(s.q_RB_SS.w()) << ',' << format_double(s.q_RB_SS.x()) << ',' << format_double(s.q_RB_SS.y())
      << ',' << format_double(s.q_RB_SS.z());
    for (int i = 0; i < 3; ++i) o << ',' << format_double(s.ft_SS.force[i]);
    for (int i = 0; i < 3; ++i) o << ',' << format_double(s.ft_SS.torque[i]);
    o << '\n';
  }
  return o.str();
}

}  // namespace hrcscan::identification
