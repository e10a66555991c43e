target_sources(tessera_core PRIVATE
  agreement.cc
  label_table.cc
)
