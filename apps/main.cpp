// Entry point of the `tailor` command line: dispatches to subcommands and
// turns library exceptions into one-line errors and exit statuses
// (1: unreadable input or bad usage, 2: input read but unusable, 3: internal error).
#include <cstdio>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "framework/core/allocator_tuning.h"
#include "framework/core/error.h"

int main(int argc, char** argv) {
  tailor::tune_allocator_for_batch_runs();
  CLI::App app{"tailor: geometry-aware pants decomposition of triangle-mesh surfaces"};
  app.require_subcommand(1);
  std::map<std::string, tailor::apps::Runner> runners;
  runners["info"] = tailor::apps::add_info_command(app);
  runners["generate"] = tailor::apps::add_generate_command(app);
  runners["decompose"] = tailor::apps::add_decompose_command(app);
  runners["validate"] = tailor::apps::add_validate_command(app);
  runners["consistent"] = tailor::apps::add_consistent_command(app);
  runners["map"] = tailor::apps::add_map_command(app);
  runners["morph"] = tailor::apps::add_morph_command(app);
  runners["experiment"] = tailor::apps::add_experiment_command(app);
  runners["view"] = tailor::apps::add_view_command(app);
  runners["render"] = tailor::apps::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    for (auto* sub : app.get_subcommands()) return runners.at(sub->get_name())();
  } catch (const tailor::ReadError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const tailor::InvalidInput& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  }
  return 1;
}
