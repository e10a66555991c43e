#include <cstdio>

#include "app/cli/commands.h"

namespace tessera::cli {

const std::vector<CommandHelp>& CommandTable() {
  static const std::vector<CommandHelp> table = {
      {"init", "create a new, empty project file", "tessera init lab.db"},
      {"import", "import recordings (tum, cad60, srl, pcd, grabber, tessera)",
       "tessera import --project lab.db recordings/rgbd_dataset_freiburg1_xyz"},
      {"info", "summarise a project", "tessera info --project lab.db --json"},
      {"frames", "list frames, with filters",
       "tessera frames --recording 1 --with-persons --limit 20"},
      {"render-frame", "draw a frame with its ground truth",
       "tessera render-frame --recording 1 --frame 0 --view cloud --out frame.png"},
      {"relink", "point a recording at the folder it was moved to",
       "tessera relink --recording 1 /data/moved/rgbd_dataset_freiburg1_xyz"},
      {"write-fixtures", "write small TUM and Tessera fixture recordings",
       "tessera write-fixtures --out /tmp/fixtures"},
      {"synth", "generate synthetic recordings of people with votes",
       "tessera synth --config sample_data/demo.json --out /tmp/demo_synth --seed 7"},
      {"help", "list every command with an example", "tessera help"},
  };
  return table;
}

void RegisterHelp(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("help", "list every command with an example");
  cmd->callback([] {
    std::printf("usage: tessera COMMAND [OPTIONS]   (tessera COMMAND --help for its options)\n\n");
    for (const auto& c : CommandTable()) {
      std::printf("  %-15s %s\n  %-15s   e.g. %s\n", c.name.c_str(), c.summary.c_str(), "",
                  c.example.c_str());
    }
    std::printf(
        "\nProject commands take --project FILE (default $TESSERA_PROJECT, else "
        "./tessera.db).\nErrors: one line on stderr, status 2 for bad input, 1 for "
        "internal failure.\n");
  });
}

}  // namespace tessera::cli
