#include "identification/friction_samples.hpp"

#include <sstream>

#include "core/io/csv_table.hpp"
#include "identification/sample_columns.hpp"

namespace hrcscan::identification {
namespace {

FrictionSamples from_table(const CsvTable& table) {
  table.require({"qw", "qx", "qy", "qz", "vx", "vy", "fx", "fy", "fz", "tx", "ty", "tz"});
  const std::size_t q[4] = {table.index("qw"), table.index("qx"), table.index("qy"), table.index("qz")};
  const std::size_t w[6] = {table.index("fx"), table.index("fy"), table.index("fz"),
                            table.index("tx"), table.index("ty"), table.index("tz")};
  const std::size_t vx = table.index("vx");
  const std::size_t vy = table.index("vy");
  FrictionSamples out;
  out.name = table.name();
  out.samples.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    FrictionSample s;
    s.q_RB_SS = unit_quaternion_cell(table, r, q);
    s.v_RE = Eigen::Vector2d(finite_cell(table, r, vx), finite_cell(table, r, vy));
    s.ft_SS = wrench_cells(table, r, w);
    out.samples.push_back(s);
  }
  return out;
}

}  // namespace

FrictionSamples read_friction_samples(const std::filesystem::path& path) { return from_table(CsvTable::read(path)); }

FrictionSamples parse_friction_samples(std::string_view text, const std::string& name) {
  return from_table(CsvTable::parse(text, name));
}

std::string friction_samples_csv(const std::vector<FrictionSample>& samples) {
  std::ostringstream o;
  o << "qw,qx,qy,qz,vx,vy,fx,fy,fz,tx,ty,tz\n";
  for (const auto& s : samples) {
    o << format_double(s.q_RB_SS.w()) << ',' << format_double(s.q_RB_SS.x()) << ',' << format_double(s.q_RB_SS.y())
      << ',' << format_double(s.q_RB_SS.z()) << ',' << format_double(s.v_RE.x()) << ',' << format_double(s.v_RE.y());
    for (int i = 0; i < 3; ++i) o << ',' << format_double(s.ft_SS.force[i]);
    for (int i = 0; i < 3; ++i) o << ',' << format_double(s.ft_SS.torque[i]);
    o << '\n';
  }
  return o.str();
}

}  // namespace hrcscan::identification
