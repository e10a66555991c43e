# Synthetic people, scenes and sensor model (`tessera synth`); no files here: io/synth writes them.
target_sources(tessera_core PRIVATE
  annotators.cc
  body.cc
  motion.cc
  population.cc
  raycast.cc
  scene.cc
  sensor.cc
  sensor_model.cc
)
