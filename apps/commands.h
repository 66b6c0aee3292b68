// Subcommands of the `tailor` CLI. Each registers its options on a CLI11 app
// and returns a function that runs it and yields the process exit status.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace tailor::apps {

using Runner = std::function<int()>;

Runner add_info_command(CLI::App& app);
Runner add_generate_command(CLI::App& app);
Runner add_decompose_command(CLI::App& app);
Runner add_validate_command(CLI::App& app);
Runner add_consistent_command(CLI::App& app);
Runner add_map_command(CLI::App& app);
Runner add_morph_command(CLI::App& app);
Runner add_experiment_command(CLI::App& app);
Runner add_view_command(CLI::App& app);
Runner add_render_command(CLI::App& app);

}  // namespace tailor::apps
