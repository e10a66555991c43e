// `tessera persons`: list, tracks, assign, rename, merge, subject.
#include <cstdio>
#include <iostream>

#include "app/cli/commands.h"
#include "io/db/project_database.h"

namespace tessera::cli {
namespace {

ProjectDatabase OpenForWriting(const Context& context) {
  return ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kWrite);
}

void RegisterList(CLI::App& parent, Context& context) {
  auto* cmd =
      parent.add_subcommand("list", "list the persons with their tracks, detections, votes");
  AddProjectOptions(*cmd, context);
  cmd->callback([&context] {
    const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
    const auto persons = db.PersonsWithStats();
    if (context.json) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& s : persons) {
        list.push_back({{"code", s.person.code},
                        {"subject", s.person.subject},
                        {"dataset", s.person.dataset},
                        {"tracks", s.tracks},
                        {"detections", s.detections},
                        {"votes", s.votes}});
      }
      PrintJson({{"persons", list}});
      return;
    }
    std::printf("%-20s %-20s %-16s %6s %10s %6s\n", "code", "subject", "dataset", "tracks",
                "detections", "votes");
    for (const auto& s : persons) {
      std::printf("%-20s %-20s %-16s %6lld %10lld %6lld\n", s.person.code.c_str(),
                  s.person.subject.c_str(), s.person.dataset.c_str(),
                  static_cast<long long>(s.tracks), static_cast<long long>(s.detections),
                  static_cast<long long>(s.votes));
    }
    if (!context.quiet) std::printf("%zu persons\n", persons.size());
  });
}

void RegisterTracks(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("tracks", "list the tracks and the persons they belong to");
  AddProjectOptions(*cmd, context);
  auto recording = std::make_shared<int64_t>(0);
  cmd->add_option("--recording", *recording, "only this recording");
  cmd->callback([&context, recording] {
    const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
    const auto tracks =
        db.Tracks(*recording > 0 ? std::optional<int64_t>(*recording) : std::nullopt);
    if (context.json) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& t : tracks) {
        list.push_back(
            {{"recording", t.recording_id},
             {"track", t.name},
             {"person", t.person_code.empty() ? nlohmann::json() : nlohmann::json(t.person_code)},
             {"source", ToString(t.source)},
             {"detections", t.detections}});
      }
      PrintJson({{"tracks", list}});
      return;
    }
    std::printf("%9s  %-20s %-20s %-12s %10s\n", "recording", "track", "person", "source",
                "detections");
    for (const auto& t : tracks) {
      std::printf("%9lld  %-20s %-20s %-12s %10lld\n", static_cast<long long>(t.recording_id),
                  t.name.c_str(), t.person_code.empty() ? "-" : t.person_code.c_str(),
                  ToString(t.source), static_cast<long long>(t.detections));
    }
    if (!context.quiet) std::printf("%zu tracks\n", tracks.size());
  });
}

void RegisterAssign(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("assign", "link a track (and its detections) to a person");
  AddProjectOptions(*cmd, context, false);
  struct Args {
    int64_t recording = 0;
    std::string track, person;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--recording", a->recording, "recording id (see 'tessera info')")->required();
  cmd->add_option("--track", a->track, "track name (see 'tessera persons tracks')")->required();
  cmd->add_option("--person", a->person, "person code; a new code creates the person")->required();
  cmd->callback([&context, a] {
    OpenForWriting(context).AssignTrack(a->recording, a->track, a->person);
    if (!context.quiet) {
      std::cout << "track " << a->track << " of recording " << a->recording << " is now person "
                << a->person << "\n";
    }
  });
}

void RegisterRename(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("rename", "give a person another code");
  AddProjectOptions(*cmd, context, false);
  auto codes = std::make_shared<std::pair<std::string, std::string>>();
  cmd->add_option("OLD", codes->first, "the person's code")->required();
  cmd->add_option("NEW", codes->second, "its new code (not taken)")->required();
  cmd->callback([&context, codes] {
    OpenForWriting(context).RenamePerson(codes->first, codes->second);
    if (!context.quiet) std::cout << "renamed " << codes->first << " to " << codes->second << "\n";
  });
}

void RegisterMerge(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("merge", "join two codes that are one person");
  AddProjectOptions(*cmd, context, false);
  auto codes = std::make_shared<std::pair<std::string, std::string>>();
  cmd->add_option("KEEP", codes->first, "the code that stays")->required();
  cmd->add_option("OTHER", codes->second, "the code whose tracks, votes and labels move to KEEP")
      ->required();
  cmd->callback([&context, codes] {
    OpenForWriting(context).MergePersons(codes->first, codes->second);
    if (!context.quiet) std::cout << "merged " << codes->second << " into " << codes->first << "\n";
  });
}

void RegisterSubject(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("subject", "say which subject (human) a person is");
  AddProjectOptions(*cmd, context, false);
  auto codes = std::make_shared<std::pair<std::string, std::string>>();
  cmd->add_option("CODE", codes->first, "the person's code")->required();
  cmd->add_option("SUBJECT", codes->second, "subject code (created when new)")->required();
  cmd->callback([&context, codes] {
    OpenForWriting(context).SetSubject(codes->first, codes->second);
    if (!context.quiet) {
      std::cout << "person " << codes->first << " is now subject " << codes->second << "\n";
    }
  });
}

}  // namespace

void RegisterPersons(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("persons", "list, assign, rename, merge persons; set subjects");
  cmd->require_subcommand(1);
  RegisterList(*cmd, context);
  RegisterTracks(*cmd, context);
  RegisterAssign(*cmd, context);
  RegisterRename(*cmd, context);
  RegisterMerge(*cmd, context);
  RegisterSubject(*cmd, context);
}

}  // namespace tessera::cli
