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
      {"attributes list", "list the attributes annotators vote on",
       "tessera attributes list --project lab.db"},
      {"attributes add", "add an attribute of the lab's own",
       "tessera attributes add wears_glasses --description \"glasses on the face\""},
      {"persons list", "list persons with subject, tracks, detections and votes",
       "tessera persons list --project lab.db --json"},
      {"persons tracks", "list tracks and the persons they belong to",
       "tessera persons tracks --recording 1"},
      {"persons assign", "link a track and its detections to a person (new codes are created)",
       "tessera persons assign --recording 1 --track t3 --person person_093"},
      {"persons rename", "give a person another code", "tessera persons rename p7 person_007"},
      {"persons merge", "join two codes that are one person (KEEP OTHER)",
       "tessera persons merge person_007 person_107"},
      {"persons subject", "set the subject (human) of a person",
       "tessera persons subject person_107 subject_7"},
      {"tracks list", "a recording's tracks with their persons, frames and reviews",
       "tessera tracks list --recording 1"},
      {"tracks merge", "join two tracks of one person (KEEP OTHER)",
       "tessera tracks merge --recording 1 t3 t7"},
      {"tracks split", "split a track at a frame; the later part has no person yet",
       "tessera tracks split --recording 1 t3 --frame 120"},
      {"tracks rename", "give a track another name", "tessera tracks rename --recording 1 t3 door"},
      {"detections list", "a recording's detections with their reviews",
       "tessera detections list --recording 1 --track t3"},
      {"detections accept", "accept detections by id or a whole track",
       "tessera detections accept --recording 1 --track t3 --reviewer ana"},
      {"detections reject", "reject detections: the export leaves them out",
       "tessera detections reject 4711 4712 --reviewer ana"},
      {"detections clear", "forget the review of detections", "tessera detections clear 4711"},
      {"vote", "cast, change or withdraw (none) one vote",
       "tessera vote --annotator ann --person person_093 --attribute gender --value yes"},
      {"votes import", "import votes from CSV (annotator,person,attribute,value)",
       "tessera votes import --project lab.db /tmp/demo_synth/votes.csv"},
      {"votes export", "write every current vote to CSV", "tessera votes export votes.csv --force"},
      {"export", "export person crops with labels as an HDF5 dataset (or the SRL layout)",
       "tessera export --project lab.db --frame-step srl_2=5 --blur-faces lab.h5"},
      {"dataset info", "counts per attribute, label, sequence and person of a dataset file",
       "tessera dataset info lab.h5"},
      {"labels", "labels from the votes, agreement figures, annotation error",
       "tessera labels --project lab.db --attribute gender --all"},
      {"conflicts", "the disagreement queue, by vote entropy",
       "tessera conflicts --project lab.db --limit 20"},
      {"adjudicate", "decide a label over the votes (none withdraws)",
       "tessera adjudicate --person person_003 --attribute gender --value yes --adjudicator ana"},
      {"features", "the 30 voxel features of Tables I and II in one voxel of a PCD cloud",
       "tessera features person.pcd --voxel -0.3,-0.3,1.0,0.3,0.3,1.3 --json"},
      {"features-cache", "compute a dataset's feature matrix into the cache, or shard K of N of it",
       "tessera features-cache --dataset lab.h5 --cache /shared/cache --shard 3/8 --shard-dir "
       "/shared/shards"},
      {"tessellations", "the tessellations of the parent volume (Algorithm 1) and their voxels",
       "tessera tessellations --box 0.6,0.6,1.8 --theta 0.1 --json"},
      {"train", "train an attribute classifier (tessellation boosting) on a dataset file",
       "tessera train --dataset demo.h5 --attribute long_hair --out long_hair.json"},
      {"classify", "classify person clouds with one or more model files",
       "tessera classify --model long_hair.json person.pcd --repeat 100"},
      {"convert-model", "write an SRL reference model (OpenCV YAML) as a Tessera model file",
       "tessera convert-model gender.yaml gender.json"},
      {"evaluate", "the paper's evaluation protocol on a dataset file, stored as an experiment",
       "tessera evaluate --dataset demo.h5 --grid demo --rounds 2"},
      {"merge synth", "join the shard folders of synth --shard into the synth folder",
       "tessera merge synth --shard-dir /shared/synth-shards --out /shared/lab-synth"},
      {"merge export", "join the shard files of export --shard into the dataset file",
       "tessera merge export --shard-dir /shared/export-shards lab.h5"},
      {"merge detect", "track and store the shards of detect --shard in the project",
       "tessera merge detect --project lab.db --shard-dir /shared/detect-shards"},
      {"merge features-cache", "join the shards of features-cache --shard into the cache file",
       "tessera merge features-cache --shard-dir /shared/shards --cache /shared/cache"},
      {"merge evaluate", "join the shards of evaluate --shard into one experiment",
       "tessera merge evaluate --project lab.db --shard-dir /shared/eval --name paper-grid"},
      {"experiments", "list the experiments stored in the project",
       "tessera experiments --project lab.db --json"},
      {"report", "an experiment as Figs. 3-6: report.html, report.json, charts, failure crops",
       "tessera report evaluate-20240501-120000 --out paper-report --failures 12"},
      {"failures", "an experiment's most confident wrong test predictions",
       "tessera failures 3 --attribute long_hair --cell ours/ycbcr/seq1-4 --limit 20"},
      {"train-detector", "train the person detector on a project's ground truth",
       "tessera train-detector --project lab.db --features frontal --out detector.json"},
      {"detect", "find persons, hands and tracks in recordings (or in PCD files, no project)",
       "tessera detect --project lab.db --model detector.json --recording 3"},
      {"evaluate-detector", "the detector's Table 2 beside PCL's people detector, 60/40 split",
       "tessera evaluate-detector --project lab.db --features frontal,width,both --json"},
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
