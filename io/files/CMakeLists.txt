target_sources(tessera_io PRIVATE
  model_file.cc
  output_file.cc
  recording_fingerprint.cc
  vote_csv.cc
)
