// ProjectDatabase: experiments and their predictions (the report and the failure browser).
#include <map>

#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

ExperimentRow ReadExperiment(const sqlite::Statement& row) {
  ExperimentRow e;
  e.id = row.Int(0);
  e.name = row.Text(1);
  e.kind = row.Text(2);
  e.options_json = row.Text(3);
  e.dataset_file = row.Text(4);
  e.results_json = row.Text(5);
  e.created_at = row.Text(6);
  return e;
}

constexpr const char* kSelectExperiment =
    "SELECT id, name, kind, options, dataset_file, results, created_at FROM experiments ";

bool IsNumber(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

int64_t ProjectDatabase::AddExperiment(const ExperimentRow& experiment,
                                       const std::vector<PredictionRow>& predictions) {
  int64_t id = 0;
  Write([&] {
    sqlite::Statement taken(db_, "SELECT 1 FROM experiments WHERE name = ?1");
    if (taken.Bind(1, experiment.name).Step()) {
      throw InputError(path_, "there is already an experiment named '" + experiment.name + "'");
    }
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO experiments (name, kind, options, dataset_file, results, created_at)
      VALUES (?1, ?2, ?3, ?4, ?5, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')))sql");
    insert.Bind(1, experiment.name).Bind(2, experiment.kind).Bind(3, experiment.options_json);
    insert.Bind(4, experiment.dataset_file).Bind(5, experiment.results_json).Run();
    id = sqlite::LastInsertId(db_);

    std::map<std::string, int64_t> attribute_ids;
    std::map<std::string, std::optional<int64_t>> person_ids;
    sqlite::Statement add(db_, R"sql(
      INSERT INTO predictions (experiment_id, cell, run, sample, attribute_id, person_id,
                               detection_id, split, label, predicted, score)
      VALUES (?1, ?2, ?3, ?4, ?5, ?6,
              (SELECT id FROM detections WHERE id = ?7), ?8, ?9, ?10, ?11))sql");
    for (const PredictionRow& p : predictions) {
      auto [a, new_attribute] = attribute_ids.try_emplace(p.attribute, 0);
      if (new_attribute) {
        const auto found = db::FindAttributeId(db_, p.attribute);
        if (!found) throw InputError(path_, "there is no attribute '" + p.attribute + "'");
        a->second = *found;
      }
      auto [person, new_person] = person_ids.try_emplace(p.person_code);
      if (new_person) person->second = db::FindPersonId(db_, p.person_code);
      add.Bind(1, id).Bind(2, p.cell).Bind(3, p.run).Bind(4, p.sample).Bind(5, a->second);
      add.Bind(6, person->second).Bind(7, p.detection_id).Bind(8, p.train ? "train" : "test");
      add.Bind(9, p.label).Bind(10, p.predicted).Bind(11, p.score).Run();
    }
  });
  return id;
}

std::vector<ExperimentRow> ProjectDatabase::Experiments() const {
  sqlite::Statement select(db_, std::string(kSelectExperiment) + "ORDER BY id");
  std::vector<ExperimentRow> rows;
  while (select.Step()) rows.push_back(ReadExperiment(select));
  return rows;
}

ExperimentRow ProjectDatabase::FindExperiment(const std::string& name_or_id) const {
  sqlite::Statement by_name(db_, std::string(kSelectExperiment) + "WHERE name = ?1");
  if (by_name.Bind(1, name_or_id).Step()) return ReadExperiment(by_name);
  if (IsNumber(name_or_id)) {
    sqlite::Statement by_id(db_, std::string(kSelectExperiment) + "WHERE id = ?1");
    if (by_id.Bind(1, static_cast<int64_t>(std::stoll(name_or_id))).Step())
      return ReadExperiment(by_id);
  }
  throw InputError(path_, "there is no experiment '" + name_or_id + "' (see tessera experiments)");
}

std::vector<PredictionRow> ProjectDatabase::Predictions(int64_t experiment_id,
                                                        const std::string& attribute) const {
  sqlite::Statement select(db_, R"sql(
    SELECT p.cell, p.run, p.sample, a.name, COALESCE(s.code, ''), p.detection_id, p.split,
           p.label, p.predicted, p.score
    FROM predictions p JOIN attributes a ON a.id = p.attribute_id
    LEFT JOIN persons s ON s.id = p.person_id
    WHERE p.experiment_id = ?1 AND (?2 = '' OR a.name = ?2)
    ORDER BY a.id, p.cell, p.run, p.sample)sql");
  select.Bind(1, experiment_id).Bind(2, attribute);
  std::vector<PredictionRow> rows;
  while (select.Step()) {
    PredictionRow p;
    p.cell = select.Text(0);
    p.run = static_cast<int>(select.Int(1));
    p.sample = select.Int(2);
    p.attribute = select.Text(3);
    p.person_code = select.Text(4);
    p.detection_id = select.OptInt(5);
    p.train = select.Text(6) == "train";
    p.label = static_cast<int>(select.Int(7));
    p.predicted = static_cast<int>(select.Int(8));
    p.score = select.OptDouble(9).value_or(0.0);
    rows.push_back(std::move(p));
  }
  return rows;
}

bool ProjectDatabase::RemoveExperiment(int64_t experiment_id) {
  bool removed = false;
  Write([&] {
    sqlite::Statement remove(db_, "DELETE FROM experiments WHERE id = ?1");
    remove.Bind(1, experiment_id).Run();
    removed = sqlite::Changes(db_) > 0;
  });
  return removed;
}

}  // namespace tessera
