#include "experiments/run/run_trace_file.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/io/input_error.hpp"

namespace hrcscan::experiments {
namespace {

// A new RunTrace column must be written and read below, then this bumped.
static_assert(sizeof(RunTrace) == 11 * sizeof(std::vector<double>) + sizeof(double),
              "RunTrace changed: write and read the new column in run_trace_file.cpp");

constexpr char kMagic[8] = {'H', 'R', 'C', 'T', 'R', 'A', 'C', 'E'};
constexpr std::uint32_t kVersion = 1;

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
void put_column(std::string& out, const std::vector<T>& c) {
  put(out, static_cast<std::uint64_t>(c.size()));
  out.append(reinterpret_cast<const char*>(c.data()), c.size() * sizeof(T));
}

struct Reader {
  const std::string& bytes;
  const std::filesystem::path& path;
  std::size_t at = 0;
  void take(void* dst, std::size_t n) {
    if (bytes.size() - at < n) throw InputError(path.string(), "truncated run trace");
    if (n == 0) return;  // an empty column's data() may be null, and memcpy's pointers must not be
    std::memcpy(dst, bytes.data() + at, n);
    at += n;
  }
  template <typename T>
  T get() {
    T v{};
    take(&v, sizeof v);
    return v;
  }
  template <typename T>
  void column(std::vector<T>& c) {
    const auto n = get<std::uint64_t>();
    if (n > (bytes.size() - at) / sizeof(T)) throw InputError(path.string(), "truncated run trace");
    c.resize(static_cast<std::size_t>(n));
    take(c.data(), c.size() * sizeof(T));
  }
};

}  // namespace

std::string run_trace_bytes(const RunTrace& t) {
  std::string out(kMagic, sizeof kMagic);
  put(out, kVersion);
  put_column(out, t.t_s);
  put_column(out, t.f_ez_n);
  put_column(out, t.f_d_n);
  put_column(out, t.true_normal_n);
  put_column(out, t.contact);
  put_column(out, t.angle_rad);
  put_column(out, t.safety_ok);
  put_column(out, t.x_m);
  put_column(out, t.y_m);
  put_column(out, t.z_m);
  put_column(out, t.gap_m);
  put(out, t.wall_time_s);
  return out;
}

RunTrace read_run_trace(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open the run trace");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader r{bytes, path};
  char magic[sizeof kMagic];
  r.take(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) throw InputError(path.string(), "not a run trace");
  if (r.get<std::uint32_t>() != kVersion) throw InputError(path.string(), "run trace of another format version");
  RunTrace t;
  r.column(t.t_s);
  r.column(t.f_ez_n);
  r.column(t.f_d_n);
  r.column(t.true_normal_n);
  r.column(t.contact);
  r.column(t.angle_rad);
  r.column(t.safety_ok);
  r.column(t.x_m);
  r.column(t.y_m);
  r.column(t.z_m);
  r.column(t.gap_m);
  t.wall_time_s = r.get<double>();
  if (r.at != bytes.size()) throw InputError(path.string(), "trailing bytes after the run trace");
  return t;
}

}  // namespace hrcscan::experiments
