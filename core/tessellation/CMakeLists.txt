target_sources(tessera_core PRIVATE
  tessellation.cc
)
