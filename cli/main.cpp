// The `reyes` command line client.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "cli/render_command.h"

int main(int argc, char** argv) {
  CLI::App app{"reyes: a RenderMan-style REYES renderer and render farm client"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("reyes ") + REYES_VERSION);

  reyes::RenderCommandOptions render;
  int bucket = 0;
  auto* cmd = app.add_subcommand("render", "render a RIB scene on this machine");
  cmd->add_option("scene", render.scene, "RIB file (.rib or .rib.gz)")->required();
  cmd->add_option("-o,--output", render.output, "write the first display to FILE (format by extension)");
  cmd->add_option("--threads", render.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
  cmd->add_option("--bucket-size", bucket, "bucket size in pixels (overrides the scene)")->check(CLI::Range(1, 4096));
  cmd->add_flag("--stats", render.stats, "print render statistics");
  bool quiet = false;
  cmd->add_flag("-q,--quiet", quiet, "no progress bar and no warnings");

  CLI11_PARSE(app, argc, argv);
  spdlog::set_pattern("%^%l%$: %v");
  if (quiet) spdlog::set_level(spdlog::level::err);
  if (cmd->parsed()) {
    if (bucket > 0) render.bucket_size = bucket;
    render.progress = !quiet;
    return reyes::run_render_command(render);
  }
  return 2;
}
