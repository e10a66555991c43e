tessera_add_test(tessera_synth_io_test
  SOURCES synth_config_test.cc
  LIBS tessera_io
  LABELS io)
