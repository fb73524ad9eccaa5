# The benchmark's scenes (configs/eval_pretrained.yaml: the same seed, instances, cameras and
# models) through the structured-light sensor model (Kinect v1, Structure Sensor: the camera of
# NOCS REAL275): emitter shadows, dark and glossy surfaces without depth, flying pixels at edges,
# range limits and temporal noise (render/sensor_presets.cpp gives the sources). Rendered into
# their own folder, so the clean benchmark's sequences stay as they are.
# sixpack eval configs/eval_sensor.yaml
run:
  name: eval_sensor
sequences:
  root: datasets/sequences_structured_light
  sensor: structured_light
  scenes: 6
  frames: 300
models:
  bottle: models/pretrained/bottle_cut/weights.safetensors
  bowl: models/pretrained/bowl_motion180/weights.safetensors
  camera: models/pretrained/camera_motion180/weights.safetensors
  can: models/pretrained/can_motion180/weights.safetensors
  laptop: models/pretrained/laptop_cut/weights.safetensors
  mug: models/pretrained/mug_cut/weights.safetensors
no_anchor:
  bottle: models/pretrained/bottle_noanchor_cut/weights.safetensors
  bowl: models/pretrained/bowl_noanchor_motion180/weights.safetensors
  camera: models/pretrained/camera_noanchor_motion180/weights.safetensors
  can: models/pretrained/can_noanchor_motion180/weights.safetensors
  laptop: models/pretrained/laptop_noanchor/weights.safetensors
  mug: models/pretrained/mug_noanchor/weights.safetensors
methods:
  # ICP again on the object's own points only (its GT mask): a diagnostic of how much of ICP's
  # score comes from the static scene the search cube also holds (table, neighbours, occluders).
  icp_object_points: true
tracker:
  # The bottle's search cube keeps the reference keypoints' axes until they are renewed: on the
  # validation sequences that gained for the bottle only (docs/experiments.md, "The search cube's
  # axes").
  cube_turn:
    bottle: 0
