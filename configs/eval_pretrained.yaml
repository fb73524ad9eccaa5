# The default benchmark (6 scenes x 300 frames at 640x480) with the committed models of
# models/pretrained/: every category, with the no-anchor ablation of each.
# sixpack eval configs/eval_pretrained.yaml
run:
  name: eval_pretrained
sequences:
  root: datasets/sequences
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
