// Commands on attributes and votes: attributes list|add, vote, votes import|export.
#include <cstdio>
#include <iostream>

#include "app/cli/commands.h"
#include "app/jobs/votes_job.h"
#include "core/util/error.h"
#include "io/db/project_database.h"

namespace tessera::cli {
namespace {

std::optional<VoteValue> ParseVoteValue(const std::string& text) {
  if (text == "yes") return VoteValue::kYes;
  if (text == "no") return VoteValue::kNo;
  if (text == "unsure") return VoteValue::kUnsure;
  if (text == "none") return std::nullopt;
  throw InputError("--value", "'" + text + "' is not yes, no, unsure or none");
}

const char* ValueText(const std::optional<VoteValue>& value) {
  return value ? ToString(*value) : "none";
}

nlohmann::json CountsJson(const VoteEditCounts& counts) {
  return {{"set", counts.set},
          {"changed", counts.changed},
          {"withdrawn", counts.withdrawn},
          {"unchanged", counts.unchanged}};
}

// "p1 gender: ann voted yes (was no)", and the like for the other outcomes.
std::string DescribeVote(const VoteEdit& edit, const CastVoteResult& result) {
  const std::string head = edit.person_code + " " + edit.attribute + ": " + edit.annotator;
  const std::string was = std::string(" (was ") + ValueText(result.old_value) + ")";
  if (result.counts.set > 0) return head + " voted " + ValueText(edit.value);
  if (result.counts.changed > 0) return head + " voted " + ValueText(edit.value) + was;
  if (result.counts.withdrawn > 0) return head + " withdrew the vote" + was;
  if (!edit.value) return head + " had no vote; nothing to withdraw";
  return head + " voted " + ValueText(edit.value) + " already; unchanged";
}

void RegisterAttributesList(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("list", "list the project's attributes");
  AddProjectOptions(*cmd, context);
  cmd->callback([&context] {
    const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
    const auto attributes = db.Attributes();
    if (context.json) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& a : attributes) {
        list.push_back({{"id", a.id}, {"name", a.name}, {"description", a.description}});
      }
      PrintJson({{"attributes", list}});
      return;
    }
    for (const auto& a : attributes)
      std::printf("%-16s %s\n", a.name.c_str(), a.description.c_str());
  });
}

void RegisterAttributesAdd(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("add", "add an attribute of the lab's own");
  AddProjectOptions(*cmd, context, false);
  auto name = std::make_shared<std::string>();
  auto description = std::make_shared<std::string>();
  cmd->add_option("NAME", *name, "lower-case letters, digits and '_', starting with a letter")
      ->required();
  cmd->add_option("--description", *description, "what yes means (shown to annotators)")
      ->required();
  cmd->callback([&context, name, description] {
    auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kWrite);
    db.AddAttribute(*name, *description);
    if (!context.quiet) std::cout << "added attribute " << *name << "\n";
  });
}

void RegisterVotesImport(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("import", "import votes from a CSV file");
  AddProjectOptions(*cmd, context);
  auto options = std::make_shared<VotesImportOptions>();
  auto csv = std::make_shared<std::string>();
  cmd->add_option("CSV", *csv, "header annotator,person,attribute,value; value none withdraws")
      ->required();
  cmd->add_flag("--skip-bad-lines", options->skip_bad_lines,
                "import the good lines and warn about each malformed one");
  cmd->callback([&context, options, csv] {
    options->project = context.ProjectPath();
    options->csv = *csv;
    const VotesImportResult result = [&] {
      TerminalProgress progress(context);
      return ImportVotes(*options, progress, context.stop.get_token());
    }();
    for (const auto& line : result.skipped) {
      std::cerr << "tessera: warning: " << *csv << ": " << line << " (skipped)\n";
    }
    if (context.json) {
      nlohmann::json document = CountsJson(result.counts);
      document["lines"] = result.lines;
      document["skipped"] = result.skipped;
      PrintJson(document);
    } else if (!context.quiet) {
      const auto& c = result.counts;
      std::printf("%lld votes read from %s: %lld set, %lld changed, %lld withdrawn, %lld unchanged",
                  static_cast<long long>(result.lines), csv->c_str(), static_cast<long long>(c.set),
                  static_cast<long long>(c.changed), static_cast<long long>(c.withdrawn),
                  static_cast<long long>(c.unchanged));
      if (!result.skipped.empty()) std::printf("; %zu bad lines skipped", result.skipped.size());
      std::printf("\n");
    }
  });
}

void RegisterVotesExport(CLI::App& parent, Context& context) {
  auto* cmd = parent.add_subcommand("export", "write every current vote to a CSV file");
  AddProjectOptions(*cmd, context);
  auto csv = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  cmd->add_option("CSV", *csv, "the file to write (annotator,person,attribute,value)")->required();
  cmd->add_flag("--force", *force, "replace the file if it exists");
  cmd->callback([&context, csv, force] {
    const int64_t count = ExportVotes(context.ProjectPath(), *csv, *force);
    if (context.json) {
      PrintJson({{"file", *csv}, {"votes", count}});
    } else if (!context.quiet) {
      std::cout << "wrote " << count << " votes to " << *csv << "\n";
    }
  });
}

}  // namespace

void RegisterAttributes(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("attributes", "list the attributes, or add one");
  cmd->require_subcommand(1);
  RegisterAttributesList(*cmd, context);
  RegisterAttributesAdd(*cmd, context);
}

void RegisterVote(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("vote", "cast, change or withdraw one annotator's vote");
  AddProjectOptions(*cmd, context);
  auto edit = std::make_shared<VoteEdit>();
  auto value = std::make_shared<std::string>();
  cmd->add_option("--annotator", edit->annotator, "who votes (created when new)")->required();
  cmd->add_option("--person", edit->person_code, "person code")->required();
  cmd->add_option("--attribute", edit->attribute, "attribute name")->required();
  cmd->add_option("--value", *value, "yes, no, unsure, or none to withdraw the vote")->required();
  cmd->callback([&context, edit, value] {
    edit->value = ParseVoteValue(*value);
    const CastVoteResult result = CastVote(context.ProjectPath(), *edit);
    if (context.json) {
      nlohmann::json document = CountsJson(result.counts);
      document["person"] = edit->person_code;
      document["attribute"] = edit->attribute;
      document["annotator"] = edit->annotator;
      document["value"] = ValueText(edit->value);
      document["was"] = ValueText(result.old_value);
      PrintJson(document);
    } else if (!context.quiet) {
      std::cout << DescribeVote(*edit, result) << "\n";
    }
  });
}

void RegisterVotes(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("votes", "import or export votes as CSV");
  cmd->require_subcommand(1);
  RegisterVotesImport(*cmd, context);
  RegisterVotesExport(*cmd, context);
}

}  // namespace tessera::cli
