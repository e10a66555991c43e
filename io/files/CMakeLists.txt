target_sources(tessera_io PRIVATE
  output_file.cc
  recording_fingerprint.cc
  vote_csv.cc
)
