target_sources(tessera_io PRIVATE
  synth_config_json.cc
  synth_output.cc
)
