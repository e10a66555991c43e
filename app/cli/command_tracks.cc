// `tessera tracks list|merge|split|rename` and `tessera detections list|accept|reject|clear`: the
// curator's review of detections and tracks (docs/studio.md, Review), as in the Studio.
#include <cstdio>
#include <iostream>

#include "app/cli/commands.h"
#include "app/jobs/review_job.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

nlohmann::json OrNull(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json();
}

void RegisterTracksList(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("list", "a recording's tracks: person, frames, reviews");
  AddProjectOptions(*cmd, context);
  auto recording = std::make_shared<int64_t>(0);
  cmd->add_option("--recording", *recording, "recording id (see 'tessera info')")->required();
  cmd->callback([&context, recording] {
    const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
    const auto tracks = ReviewTracks(db, *recording);
    if (context.json) {
      nlohmann::json list = nlohmann::json::array();
      for (const TrackReview& t : tracks) {
        list.push_back(
            {{"track", t.track.name.empty() ? nlohmann::json() : nlohmann::json(t.track.name)},
             {"person",
              t.track.person_code.empty() ? nlohmann::json() : nlohmann::json(t.track.person_code)},
             {"source", ToString(t.track.source)},
             {"detections", t.detections.size()},
             {"first_frame", t.FirstFrame()},
             {"last_frame", t.LastFrame()},
             {"accepted", t.accepted},
             {"rejected", t.rejected}});
      }
      PrintJson({{"recording", *recording}, {"tracks", list}});
      return;
    }
    std::printf("%-20s %-20s %-12s %10s %13s %8s %8s\n", "track", "person", "source", "detections",
                "frames", "accepted", "rejected");
    for (const TrackReview& t : tracks) {
      const std::string frames =
          std::to_string(t.FirstFrame()) + "-" + std::to_string(t.LastFrame());
      std::printf("%-20s %-20s %-12s %10zu %13s %8lld %8lld\n",
                  t.track.name.empty() ? "(no track)" : t.track.name.c_str(),
                  t.track.person_code.empty() ? "-" : t.track.person_code.c_str(),
                  ToString(t.track.source), t.detections.size(), frames.c_str(),
                  static_cast<long long>(t.accepted), static_cast<long long>(t.rejected));
    }
    if (!context.quiet) std::printf("%zu tracks\n", tracks.size());
  });
}

// merge, split and rename: one recording, one track, one more name.
void RegisterTrackEdit(CLI::App& parent, Context& context, TrackEditKind kind) {
  const char* name = kind == TrackEditKind::kMerge   ? "merge"
                     : kind == TrackEditKind::kSplit ? "split"
                                                     : "rename";
  const char* help =
      kind == TrackEditKind::kMerge
          ? "join two tracks of one person (KEEP OTHER): OTHER's detections join KEEP"
      : kind == TrackEditKind::kSplit
          ? "split a track at a frame: from --frame on, a new track with no person"
          : "give a track another name (TRACK NEW)";
  auto* cmd = parent.add_subcommand(name, help);
  AddProjectOptions(*cmd, context, false);
  auto edit = std::make_shared<TrackEdit>();
  edit->kind = kind;
  auto new_name = std::make_shared<std::string>();
  cmd->add_option("--recording", edit->recording_id, "recording id (see 'tessera info')")
      ->required();
  cmd->add_option(kind == TrackEditKind::kMerge ? "KEEP" : "TRACK", edit->track,
                  "the track (see 'tessera tracks list')")
      ->required();
  if (kind == TrackEditKind::kMerge) {
    cmd->add_option("OTHER", edit->other, "the track that joins KEEP and is removed")->required();
  } else if (kind == TrackEditKind::kSplit) {
    cmd->add_option("--frame", edit->from_frame, "the first frame index of the new track")
        ->required();
    cmd->add_option("--name", *new_name, "the new track's name (default TRACK.FRAME)");
  } else {
    cmd->add_option("NEW", edit->other, "the new name (not taken in the recording)")->required();
  }
  cmd->callback([&context, edit, new_name] {
    TrackEdit e = *edit;
    if (e.kind == TrackEditKind::kSplit) {
      e.other = new_name->empty()
                    ? SplitTrackName(ProjectDatabase::Open(context.ProjectPath(),
                                                           ProjectDatabase::Access::kRead),
                                     e.recording_id, e.track, e.from_frame)
                    : *new_name;
    }
    ApplyTrackEdit(context.ProjectPath(), e);
    if (context.quiet) return;
    switch (e.kind) {
      case TrackEditKind::kMerge:
        std::cout << "merged track " << e.other << " into " << e.track << "\n";
        break;
      case TrackEditKind::kSplit:
        std::cout << "split track " << e.track << " at frame " << e.from_frame << ": frames from "
                  << e.from_frame << " on are track " << e.other << "\n";
        break;
      default:
        std::cout << "renamed track " << e.track << " to " << e.other << "\n";
    }
  });
}

void RegisterDetectionsList(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("list", "a recording's detections with their reviews");
  AddProjectOptions(*cmd, context);
  auto recording = std::make_shared<int64_t>(0);
  auto track = std::make_shared<std::string>();
  cmd->add_option("--recording", *recording, "recording id (see 'tessera info')")->required();
  cmd->add_option("--track", *track, "only this track's");
  cmd->callback([&context, recording, track] {
    const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
    nlohmann::json list = nlohmann::json::array();
    bool found = track->empty();
    if (!context.json) {
      std::printf("%10s %8s %-20s %-20s %8s %-9s\n", "detection", "frame", "track", "person",
                  "score", "review");
    }
    size_t count = 0;
    for (const TrackReview& t : ReviewTracks(db, *recording)) {
      if (!track->empty() && t.track.name != *track) continue;
      found = true;
      for (const TrackDetection& d : t.detections) {
        ++count;
        const char* review = d.review ? ToString(*d.review) : "-";
        if (context.json) {
          list.push_back({{"id", d.id},
                          {"frame", d.frame_index},
                          {"track", t.track.name},
                          {"person", t.track.person_code},
                          {"score", OrNull(d.score)},
                          {"review", d.review ? nlohmann::json(review) : nlohmann::json()}});
          continue;
        }
        std::printf("%10lld %8ld %-20s %-20s %8s %-9s\n", static_cast<long long>(d.id),
                    d.frame_index, t.track.name.empty() ? "-" : t.track.name.c_str(),
                    t.track.person_code.empty() ? "-" : t.track.person_code.c_str(),
                    d.score ? std::to_string(*d.score).substr(0, 8).c_str() : "-", review);
      }
    }
    if (!found) {
      throw InputError(context.ProjectPath(), "recording " + std::to_string(*recording) +
                                                  " has no track '" + *track + "'");
    }
    if (context.json) {
      PrintJson({{"recording", *recording}, {"detections", list}});
    } else if (!context.quiet) {
      std::printf("%zu detections\n", count);
    }
  });
}

// accept, reject, clear: detections by id, or every detection of one track.
void RegisterReview(CLI::App& parent, Context& context, std::optional<DetectionReview> review) {
  const char* name = !review                                 ? "clear"
                     : *review == DetectionReview::kAccepted ? "accept"
                                                             : "reject";
  const char* help = !review ? "forget the review of detections"
                     : *review == DetectionReview::kAccepted
                         ? "accept detections (by id, or a whole track)"
                         : "reject detections: the export leaves them out";
  auto* cmd = parent.add_subcommand(name, help);
  AddProjectOptions(*cmd, context, false);
  struct Args {
    std::vector<int64_t> ids;
    int64_t recording = 0;
    std::string track, reviewer;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("ID", a->ids, "detection ids (see 'tessera detections list')");
  cmd->add_option("--recording", a->recording, "with --track: the recording");
  cmd->add_option("--track", a->track, "every detection of this track")->needs("--recording");
  if (review) cmd->add_option("--reviewer", a->reviewer, "who decided")->required();
  cmd->callback([&context, a, review, name] {
    std::vector<int64_t> ids = a->ids;
    if (!a->track.empty()) {
      const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
      bool found = false;
      for (const TrackReview& t : ReviewTracks(db, a->recording)) {
        if (t.track.name != a->track) continue;
        found = true;
        for (const TrackDetection& d : t.detections) ids.push_back(d.id);
      }
      if (!found) {
        throw InputError(context.ProjectPath(), "recording " + std::to_string(a->recording) +
                                                    " has no track '" + a->track + "'");
      }
    }
    if (ids.empty()) throw InputError("ID", "name detections by id or give --track");
    const int64_t changed = ReviewDetections(context.ProjectPath(), ids, review, a->reviewer);
    if (!context.quiet) {
      std::printf("%s: %lld of %zu detections changed\n", name, static_cast<long long>(changed),
                  ids.size());
    }
  });
}

}  // namespace

void RegisterTrackCommands(CLI::App& app, Context& context) {
  auto* tracks = app.add_subcommand("tracks", "a recording's tracks: list, merge, split, rename");
  tracks->require_subcommand(1);
  RegisterTracksList(*tracks, context);
  RegisterTrackEdit(*tracks, context, TrackEditKind::kMerge);
  RegisterTrackEdit(*tracks, context, TrackEditKind::kSplit);
  RegisterTrackEdit(*tracks, context, TrackEditKind::kRename);

  auto* detections =
      app.add_subcommand("detections", "review detections: list, accept, reject, clear");
  detections->require_subcommand(1);
  RegisterDetectionsList(*detections, context);
  RegisterReview(*detections, context, DetectionReview::kAccepted);
  RegisterReview(*detections, context, DetectionReview::kRejected);
  RegisterReview(*detections, context, std::nullopt);
}

}  // namespace tessera::cli
