// ProjectDatabase: adjudications, reference labels and synthetic ground truth.
#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

// The decisions a SELECT of (person code, attribute, value, source[, note, decided_at]) returns.
std::vector<Decision> ReadDecisions(sqlite::Statement& select, bool with_note) {
  std::vector<Decision> decisions;
  while (select.Step()) {
    Decision d;
    d.person_code = select.Text(0);
    d.attribute = select.Text(1);
    const int64_t value = select.Int(2);
    if (value != 0 && value != 1) db::ThrowDamaged("a decided label of " + std::to_string(value));
    d.value = static_cast<int>(value);
    d.source = select.Text(3);
    if (with_note) {
      d.note = select.Text(4);
      d.decided_at = select.Text(5);
    }
    decisions.push_back(std::move(d));
  }
  return decisions;
}

}  // namespace

bool ProjectDatabase::Adjudicate(const std::string& person_code, const std::string& attribute,
                                 std::optional<int> value, const std::string& adjudicator,
                                 const std::string& note) {
  if (value && *value != 0 && *value != 1) {
    throw InputError(std::string("--value"),
                     "an adjudication is 1 (yes) or 0 (no), not " + std::to_string(*value));
  }
  if (value && adjudicator.empty()) {
    throw InputError(std::string("--adjudicator"), "an adjudication needs the adjudicator's name");
  }
  bool changed = false;
  Write([&] {
    const auto person_id = db::FindPersonId(db_, person_code);
    if (!person_id) {
      throw InputError(path_, "there is no person '" + person_code + "' in the project");
    }
    const auto attribute_id = db::FindAttributeId(db_, attribute);
    if (!attribute_id) {
      throw InputError(path_, "there is no attribute '" + attribute + "' in the project");
    }
    if (!value) {
      sqlite::Statement remove(
          db_, "DELETE FROM adjudications WHERE person_id = ?1 AND attribute_id = ?2");
      remove.Bind(1, *person_id).Bind(2, *attribute_id).Run();
      changed = sqlite::Changes(db_) > 0;
      return;
    }
    // The adjudicator is an annotator (created when new); the decision is not a vote.
    auto adjudicator_id = db::FindAnnotatorId(db_, adjudicator);
    if (!adjudicator_id) {
      sqlite::Statement insert(db_, R"sql(
        INSERT INTO annotators (name, created_at)
        VALUES (?1, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')))sql");
      insert.Bind(1, adjudicator).Run();
      adjudicator_id = sqlite::LastInsertId(db_);
    }
    sqlite::Statement upsert(db_, R"sql(
      INSERT INTO adjudications (person_id, attribute_id, value, adjudicator_id, note, decided_at)
      VALUES (?1, ?2, ?3, ?4, ?5, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
      ON CONFLICT (person_id, attribute_id) DO UPDATE
        SET value = excluded.value, adjudicator_id = excluded.adjudicator_id,
            note = excluded.note, decided_at = excluded.decided_at)sql");
    upsert.Bind(1, *person_id).Bind(2, *attribute_id).Bind(3, *value).Bind(4, *adjudicator_id);
    upsert.Bind(5, note).Run();
    changed = true;
  });
  return changed;
}

std::vector<Decision> ProjectDatabase::Adjudications() const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.code, t.name, j.value, coalesce(a.name, ''), j.note, j.decided_at
    FROM adjudications j
    JOIN persons p ON p.id = j.person_id
    JOIN attributes t ON t.id = j.attribute_id
    LEFT JOIN annotators a ON a.id = j.adjudicator_id
    ORDER BY p.code, t.id)sql");
  return ReadDecisions(select, true);
}

std::vector<Decision> ProjectDatabase::ReferenceLabels() const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.code, t.name, r.value, r.source
    FROM reference_labels r
    JOIN persons p ON p.id = r.person_id
    JOIN attributes t ON t.id = r.attribute_id
    ORDER BY p.code, t.id, r.source)sql");
  return ReadDecisions(select, false);
}

std::vector<Decision> ProjectDatabase::GroundTruthAttributes() const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.code, t.name, g.value, ''
    FROM ground_truth_attributes g
    JOIN persons p ON p.id = g.person_id
    JOIN attributes t ON t.id = g.attribute_id
    ORDER BY p.code, t.id)sql");
  return ReadDecisions(select, false);
}

}  // namespace tessera
