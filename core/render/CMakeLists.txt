target_sources(tessera_core PRIVATE
  fixture_scene.cc
  frame_views.cc
  chart.cc
  cloud_scene.cc
)
