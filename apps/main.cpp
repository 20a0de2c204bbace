// tinopt: terrain TINs whose edges follow the sharp features of the ground.
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <new>

#include "commands.h"
#include "core/error.h"
#include "core/huge_pages.h"
#include "io/cleanup.h"

namespace {
// An array this large gets pages of its own from malloc (mmap) and asks for 2 MiB pages.
constexpr std::size_t kLargeArrayBytes = std::size_t{4} << 20;
}  // namespace

// Every large array asks for 2 MiB pages before its first use: the optimiser, CGAL and the statistics read
// their arrays at random, and with 4 KiB pages nearly every such read also walks the page table. On the
// 2 M-triangle road greedy took 20 % less time and annealing 5 % (docs/optimizer.md, "Speed and memory").
// The sanitizers keep their own operator new. The default operator delete frees, as it should: this one
// allocates with malloc, as the default does.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TINOPT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define TINOPT_SANITIZED 1
#endif
#endif
#ifndef TINOPT_SANITIZED
void* operator new(std::size_t bytes) {
  void* p = std::malloc(bytes > 0 ? bytes : 1);
  if (!p) throw std::bad_alloc();
  if (bytes >= kLargeArrayBytes) tinopt::advise_huge_pages(p, bytes);
  return p;
}
#endif

int main(int argc, char** argv) {
  // Large arrays get pages of their own, given back when freed, so the resident size follows what is
  // alive; the stages of `run` return the small-block heap's free pages as they end (malloc_trim).
  // Keeping all freed memory for reuse (a 1 GiB threshold) saved page faults, about 1 % of the time, but
  // left freed arrays resident where the next ones did not fit: 440-510 MB at 1 M points against 390.
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kLargeArrayBytes));
  mallopt(M_TRIM_THRESHOLD, -1);
  tinopt::install_signal_cleanup();  // Ctrl-C and kill remove the temporary outputs
  CLI::App app{"tinopt - terrain TINs whose edges follow the sharp features of the ground"};
  app.set_version_flag("--version", "tinopt " TINOPT_VERSION);
  app.require_subcommand(1);
  tinopt::cli::add_triangulate_command(app);
  tinopt::cli::add_optimize_command(app);
  tinopt::cli::add_stats_command(app);
  tinopt::cli::add_rasterize_command(app);
  tinopt::cli::add_contour_command(app);
  tinopt::cli::add_render_command(app);
  tinopt::cli::add_run_command(app, argc, argv);
  tinopt::cli::add_tiles_command(app, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const tinopt::Error& e) {
    std::fprintf(stderr, "tinopt: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tinopt: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tinopt: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
