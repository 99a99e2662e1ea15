// The Elite command port's JSON framer fed 1 MiB in small chunks (one object, or
// many small replies): linear framing keeps this near memcpy speed per byte.

#include <benchmark/benchmark.h>

#include <string>

#include "core/drivers/json_object_framer.hpp"

namespace {

using hrcscan::drivers::JsonObjectFramer;

std::string one_big_object(std::size_t bytes) {
  std::string s = "{\"a\":[";
  while (s.size() + 40 < bytes) s += "{\"k\":\"x\\\"}{]\",\"v\":[1,2,{\"w\":3}]},";
  s += "0]}\n";
  return s;
}

std::string many_replies(std::size_t bytes) {
  std::string s;
  for (long id = 1; s.size() < bytes; ++id) {
    s += "{\"jsonrpc\":\"2.0\",\"result\":\"[0.1,0.2]\",\"id\":" + std::to_string(id) + "}\n";
  }
  return s;
}

void feed(benchmark::State& state, const std::string& text) {
  const auto chunk = static_cast<std::size_t>(state.range(0));
  std::string object, why;
  std::size_t objects = 0;
  for (auto _ : state) {
    JsonObjectFramer framer(2 << 20);
    for (std::size_t at = 0; at < text.size(); at += chunk) {
      framer.append(text.data() + at, std::min(chunk, text.size() - at));
      while (framer.next(object, why) == JsonObjectFramer::Result::kObject) ++objects;
    }
  }
  benchmark::DoNotOptimize(objects);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_JsonFramerOneMiBObject(benchmark::State& state) {
  static const std::string text = one_big_object(1 << 20);
  feed(state, text);
}
BENCHMARK(BM_JsonFramerOneMiBObject)->Arg(64)->Arg(1460)->Arg(4096)->Unit(benchmark::kMillisecond);

void BM_JsonFramerOneMiBOfReplies(benchmark::State& state) {
  static const std::string text = many_replies(1 << 20);
  feed(state, text);
}
BENCHMARK(BM_JsonFramerOneMiBOfReplies)->Arg(64)->Arg(4096)->Unit(benchmark::kMillisecond);

}  // namespace
