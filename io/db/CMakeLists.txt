# The project database (SQLite). The schema migrations are compiled into the binary, in order.
set(TESSERA_MIGRATIONS
  ${CMAKE_SOURCE_DIR}/schemas/migrations/0001_initial.sql
  ${CMAKE_SOURCE_DIR}/schemas/migrations/0002_indexes_vote_history.sql
  ${CMAKE_SOURCE_DIR}/schemas/migrations/0003_mask_value.sql
  ${CMAKE_SOURCE_DIR}/schemas/migrations/0004_experiment_cells.sql
  ${CMAKE_SOURCE_DIR}/schemas/migrations/0005_detector.sql
  ${CMAKE_SOURCE_DIR}/schemas/migrations/0006_review.sql
)
tessera_embed_text(TARGET tessera_migrations_sql OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/migrations_sql.cc
                   NAMESPACE tessera::migrations FILES ${TESSERA_MIGRATIONS})
add_dependencies(tessera_io tessera_migrations_sql)

target_sources(tessera_io PRIVATE
  db_util.cc
  detector_runs.cc
  experiments.cc
  frames.cc
  labels.cc
  persons.cc
  tracks.cc
  migrations.cc
  project_database.cc
  recording_writer.cc
  recordings.cc
  sqlite_handle.cc
  votes.cc
  ${CMAKE_CURRENT_BINARY_DIR}/migrations_sql.cc
)
