// The hquad command line: the subcommands (info.cpp, field.cpp,
// constraints.cpp, remesh.cpp, batch.cpp, serve.cpp), the app-wide options and the dispatch.
#include <malloc.h>
#include <tbb/global_control.h>

#include <memory>

#include "cli.h"

int main(int argc, char** argv) {
  using namespace hquad_cli;
  // glibc raises its mmap threshold to the size of every mmapped block freed
  // (up to 32 MiB), after which the pipeline's many mid-sized buffers come
  // from the heap and stay resident once freed: a fixed threshold keeps the
  // large ones (per-vertex arrays of a big mesh) mapped only while used. On
  // the 500k-vertex torus glibc's own start value (128 KiB) took the peak RSS
  // from 451-533 MiB to 379-391 MiB. 4 MiB with a 64 MiB trim threshold keeps
  // the buffers of a mesh up to about 500k vertices on the heap, where they
  // are reused instead of mapped, faulted in page by page and unmapped again
  // on every call: page faults fall 34k -> 10k on nefertiti (35k vertices),
  // CPU time 10-15% at 134k-500k, for about 10 MiB more peak RSS
  // (docs/PERFORMANCE.md). The output does not depend on it.
  mallopt(M_MMAP_THRESHOLD, 4 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 64 * 1024 * 1024);
  CLI::App app{std::string("hquad ") + hquad::version() +
               " - quad-dominant remeshing of triangle meshes with harmonic fields"};
  app.footer(kExitCodesHelp);
  app.set_version_flag("--version", std::string("hquad ") + hquad::version());
  // Results do not depend on it: parallel loops write to fixed slots.
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores); the output does not depend on it")
      ->check(CLI::Range(0, 1024));
  app.require_subcommand(1);
  const Subcommand commands[] = {add_info(app), add_field(app), add_constraints(app), add_remesh(app), add_batch(app),
                                 add_serve(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    print_usage_error(e.what());
    return kUsage;
  }
  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  for (const Subcommand& c : commands)
    if (*c.app) return run_mapping_errors(c.run);
  return kUsage;
}
