// Labels from votes: labels (the table with agreement figures), conflicts (the disagreement queue)
// and adjudicate (an adjudicator decides).
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "app/jobs/labels_job.h"
#include "app/jobs/review_job.h"
#include "core/labels/label_rule.h"
#include "core/util/error.h"
#include "io/db/project_database.h"

namespace tessera::cli {
namespace {

using nlohmann::json;

const char* LabelText(int label) {
  switch (label) {
    case kLabelYes:
      return "yes";
    case kLabelNo:
      return "no";
    case kLabelTie:
      return "tie";
    default:
      return "too few";
  }
}

json OptionalNumber(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

std::string Figure(const std::optional<double>& value) {
  if (!value) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", *value);
  return text;
}

json VotesJson(const VoteCounts& c) { return {{"yes", c.yes}, {"no", c.no}, {"unsure", c.unsure}}; }

// A row that needs a look: the votes tie or disagree, or some annotator voted but too few did.
bool IsConflictRow(const PersonLabel& p) {
  return p.tie || p.conflict || (p.vote_label == kLabelTooFewVotes && p.counts.Total() > 0);
}

json LabelsJson(const std::vector<AttributeLabels>& labels, int min_votes) {
  json attributes = json::array();
  for (const AttributeLabels& a : labels) {
    json persons = json::array();
    for (const PersonLabel& p : a.persons) {
      persons.push_back(
          {{"person", p.person},
           {"label", p.label},
           {"vote_label", p.vote_label},
           {"votes", VotesJson(p.counts)},
           {"tie", p.tie},
           {"conflict", p.conflict},
           {"entropy", p.entropy},
           {"basis", ToString(p.basis)},
           {"decided_by", p.basis == LabelBasis::kVotes ? json(nullptr) : json(p.decided_by)},
           {"truth", p.truth ? json(*p.truth) : json(nullptr)}});
    }
    const AttributeAgreement& g = a.agreement;
    json cohen = json::array();
    for (const PairKappa& k : g.cohen_kappa) {
      cohen.push_back({{"a", k.annotator_a},
                       {"b", k.annotator_b},
                       {"value", OptionalNumber(k.kappa)},
                       {"persons", k.persons}});
    }
    json errors = json::array();
    for (const AnnotationError& e : a.errors) {
      errors.push_back({{"annotator", e.annotator},
                        {"rated", e.rated},
                        {"wrong", e.wrong},
                        {"unsure", e.unsure},
                        {"rate", e.rated > 0 ? json(e.Rate()) : json(nullptr)}});
    }
    attributes.push_back(
        {{"attribute", a.attribute},
         {"counts",
          {{"yes", a.Count(kLabelYes)},
           {"no", a.Count(kLabelNo)},
           {"too_few", a.Count(kLabelTooFewVotes)},
           {"tie", a.Count(kLabelTie)}}},
         {"persons", persons},
         {"fleiss_kappa",
          {{"value", OptionalNumber(g.fleiss_kappa)},
           {"persons", g.fleiss_persons},
           {"annotators", g.annotators}}},
         {"krippendorff_alpha",
          {{"value", OptionalNumber(g.krippendorff_alpha)}, {"votes", g.alpha_votes}}},
         {"cohen_kappa", cohen},
         {"annotation_error", errors}});
  }
  return {{"min_votes", min_votes}, {"attributes", attributes}};
}

void PrintAttribute(const AttributeLabels& a, bool all) {
  const AttributeAgreement& g = a.agreement;
  std::printf("%s: %d yes, %d no, %d too few, %d tie (%zu persons)\n", a.attribute.c_str(),
              a.Count(kLabelYes), a.Count(kLabelNo), a.Count(kLabelTooFewVotes), a.Count(kLabelTie),
              a.persons.size());
  if (g.annotators.empty()) {
    std::printf("  no yes/no votes\n");
  } else {
    std::printf(
        "  fleiss_kappa %s over %d persons rated by all %zu annotators; "
        "krippendorff_alpha %s (%d votes)\n",
        Figure(g.fleiss_kappa).c_str(), g.fleiss_persons, g.annotators.size(),
        Figure(g.krippendorff_alpha).c_str(), g.alpha_votes);
  }
  if (!g.cohen_kappa.empty()) {
    std::string line = "  cohen_kappa";
    for (size_t i = 0; i < g.cohen_kappa.size(); ++i) {
      const PairKappa& k = g.cohen_kappa[i];
      line += (i == 0 ? " " : ", ") + k.annotator_a + "/" + k.annotator_b + " " + Figure(k.kappa) +
              " (" + std::to_string(k.persons) + ")";
    }
    std::printf("%s\n", line.c_str());
  }
  if (!a.errors.empty()) {
    std::string line = "  annotation error";
    for (size_t i = 0; i < a.errors.size(); ++i) {
      const AnnotationError& e = a.errors[i];
      char figure[64];
      std::snprintf(figure, sizeof figure, "%.1f%% (%d of %d)", 100.0 * e.Rate(), e.wrong, e.rated);
      line += (i == 0 ? " " : ", ") + e.annotator + " " + figure;
    }
    std::printf("%s\n", line.c_str());
  }

  bool with_truth = false;
  std::vector<const PersonLabel*> rows, rest;
  for (const PersonLabel& p : a.persons) {
    with_truth = with_truth || p.truth.has_value();
    (IsConflictRow(p) ? rows : rest).push_back(&p);
  }
  const size_t conflicts = rows.size();
  if (all) rows.insert(rows.end(), rest.begin(), rest.end());
  if (!rows.empty()) {
    std::printf("  %-20s %-8s %4s %4s %6s %s %s\n", "person", "label", "yes", "no", "unsure",
                with_truth ? " truth  " : "", "basis");
    for (const PersonLabel* p : rows) {
      std::string basis = ToString(p->basis);
      if (p->basis != LabelBasis::kVotes && !p->decided_by.empty()) {
        basis += " (" + p->decided_by + ")";
      }
      std::string truth;
      if (with_truth) {
        char column[16];
        std::snprintf(column, sizeof column, " %-7s", p->truth ? LabelText(*p->truth) : "-");
        truth = column;
      }
      std::printf("  %-20s %-8s %4d %4d %6d %s %s\n", p->person.c_str(), LabelText(p->label),
                  p->counts.yes, p->counts.no, p->counts.unsure, truth.c_str(), basis.c_str());
    }
  }
  if (!all) {
    std::printf("  %zu in conflict listed, %zu others not (--all lists every person)\n", conflicts,
                rest.size());
  }
}

std::optional<int> ParseDecision(const std::string& value) {
  if (value == "yes") return kLabelYes;
  if (value == "no") return kLabelNo;
  if (value == "none") return std::nullopt;
  throw InputError(std::string("--value"), "must be yes, no or none, not '" + value + "'");
}

}  // namespace

void RegisterLabels(CLI::App& app, Context& context) {
  {
    auto* cmd = app.add_subcommand(
        "labels", "labels from the votes, with agreement figures and annotation error");
    cmd->footer(
        "Labels: the majority of the yes/no votes, needing --min-votes of them; unsure votes are\n"
        "counted but never decide; an adjudication, else a dataset's reference label, overrides.\n"
        "The text lists per attribute the persons whose votes tie, disagree or are too few (with\n"
        "some votes); --all lists every person, conflicts first. --json always holds every\n"
        "person, in person-code order.");
    AddProjectOptions(*cmd, context);
    struct Args {
      std::vector<std::string> attributes;
      int min_votes = 2;
      bool all = false;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("--attribute", a->attributes, "only this attribute (repeat for more)")
        ->delimiter(',');
    cmd->add_option("--min-votes", a->min_votes, "yes/no votes a majority needs (default 2)");
    cmd->add_flag("--all", a->all, "list every person, not only the conflicts");
    cmd->callback([&context, a] {
      const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
      const auto labels = ComputeProjectLabels(db, a->attributes, a->min_votes);
      if (context.json) {
        PrintJson(LabelsJson(labels, a->min_votes));
        return;
      }
      for (size_t i = 0; i < labels.size(); ++i) {
        if (i > 0) std::printf("\n");
        PrintAttribute(labels[i], a->all);
      }
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "conflicts", "the disagreement queue: undecided persons by vote entropy, highest first");
    AddProjectOptions(*cmd, context);
    struct Args {
      std::vector<std::string> attributes;
      int min_votes = 2;
      int64_t limit = 0;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("--attribute", a->attributes, "only this attribute (repeat for more)")
        ->delimiter(',');
    cmd->add_option("--min-votes", a->min_votes, "yes/no votes a majority needs (default 2)");
    cmd->add_option("--limit", a->limit, "at most this many entries");
    cmd->callback([&context, a] {
      if (a->limit < 0) throw InputError(std::string("--limit"), "must not be negative");
      const auto db = ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
      const auto queue = ConflictQueue(ComputeProjectLabels(db, a->attributes, a->min_votes));
      size_t shown = queue.size();
      if (a->limit > 0) shown = std::min(shown, static_cast<size_t>(a->limit));
      if (context.json) {
        json list = json::array();
        for (size_t i = 0; i < shown; ++i) {
          const Conflict& c = queue[i];
          list.push_back({{"person", c.person},
                          {"attribute", c.attribute},
                          {"votes", VotesJson(c.counts)},
                          {"label", c.label},
                          {"entropy", c.entropy}});
        }
        PrintJson({{"conflicts", list}, {"total", queue.size()}});
        return;
      }
      if (shown > 0) {
        std::printf("%7s  %-16s %-20s %4s %4s %6s  %s\n", "entropy", "attribute", "person", "yes",
                    "no", "unsure", "label");
      }
      for (size_t i = 0; i < shown; ++i) {
        const Conflict& c = queue[i];
        std::printf("%7.3f  %-16s %-20s %4d %4d %6d  %s\n", c.entropy, c.attribute.c_str(),
                    c.person.c_str(), c.counts.yes, c.counts.no, c.counts.unsure,
                    LabelText(c.label));
      }
      if (!context.quiet) {
        std::printf("%zu conflicts%s\n", queue.size(),
                    shown < queue.size() ? (" (" + std::to_string(shown) + " shown)").c_str() : "");
      }
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "adjudicate", "decide a person's label, overriding the votes (none withdraws)");
    AddProjectOptions(*cmd, context, false);
    struct Args {
      std::string person, attribute, value, adjudicator, note;
    };
    auto a = std::make_shared<Args>();
    cmd->add_option("--person", a->person, "person code")->required();
    cmd->add_option("--attribute", a->attribute, "attribute name")->required();
    cmd->add_option("--value", a->value, "yes, no, or none to withdraw the adjudication")
        ->required();
    cmd->add_option("--adjudicator", a->adjudicator, "who decides (created as an annotator)")
        ->required();
    cmd->add_option("--note", a->note, "why, kept with the decision");
    cmd->callback([&context, a] {
      const std::optional<int> value = ParseDecision(a->value);
      const bool changed = AdjudicateLabel(context.ProjectPath(), a->person, a->attribute, value,
                                           a->adjudicator, a->note);
      if (context.quiet) return;
      if (value) {
        std::cout << a->person << " " << a->attribute << ": " << a->value << " (adjudicated by "
                  << a->adjudicator << ")\n";
      } else if (changed) {
        std::cout << a->person << " " << a->attribute << ": adjudication withdrawn\n";
      } else {
        std::cout << a->person << " " << a->attribute << ": there was no adjudication\n";
      }
    });
  }
}

}  // namespace tessera::cli
