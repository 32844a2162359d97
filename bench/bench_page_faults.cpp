// bench_page_faults: what this machine charges for memory touched for the first time (a minor
// page fault per 4 kB page) against memory touched again, the cost behind
// FractureSystemSettings::warm_up. Maps a fresh block, writes one byte per page, frees it;
// then writes the same amount into a block kept mapped. Medians of several runs.
#include <sys/mman.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/detail/statistics.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Writes one byte per page of [p, p + bytes); returns the time (us) per page.
double touch_pages(char* p, size_t bytes, size_t page) {
  const auto t0 = Clock::now();
  for (size_t i = 0; i < bytes; i += page) p[i] = static_cast<char>(i);
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  return us / static_cast<double>(bytes / page);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Cost of first-touch page faults against touching mapped memory again"};
  int megabytes = 64, runs = 5;
  app.add_option("--mb", megabytes, "Block size (MB)")->check(CLI::PositiveNumber);
  app.add_option("--runs", runs, "Repetitions (medians are reported)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  const size_t bytes = static_cast<size_t>(megabytes) << 20;
  std::vector<double> fresh, again;
  for (int r = 0; r < runs; ++r) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) {
      std::fprintf(stderr, "bench_page_faults: mmap of %d MB failed\n", megabytes);
      return 1;
    }
    fresh.push_back(touch_pages(static_cast<char*>(p), bytes, page));
    again.push_back(touch_pages(static_cast<char*>(p), bytes, page));
    munmap(p, bytes);
  }
  const double first = fracture::detail::median(fresh), second = fracture::detail::median(again);
  std::printf("%d MB in %zu-byte pages, %d runs: first touch %.3f us per page (%.1f ms per MB), touched again %.4f us per page\n", megabytes, page,
              runs, first, first * static_cast<double>((1 << 20) / page) / 1000, second);
  fracture::tools::JsonLine json;
  json.add("megabytes", megabytes).add("page_bytes", static_cast<long long>(page)).add("runs", runs);
  json.add("first_touch_us_per_page", first).add("again_us_per_page", second).add("first_over_again", first / second);
  std::printf("%s\n", json.str().c_str());
  return 0;
}
