target_sources(tessera_io PRIVATE
  content_hash.cc
  detector_model_file.cc
  model_file.cc
  output_file.cc
  shard_files.cc
  temporary_files.cc
  recording_fingerprint.cc
  srl_yaml_model.cc
  vote_csv.cc
)
