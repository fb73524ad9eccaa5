# Validation sequences for tuning the tracker and choosing training cycles: val-split instances
# in other scenes (seed 1275), so choices are made without looking at the benchmark's test
# sequences. Ten scenes film ten val instances per category (one track each): the first four
# scenes and instances alone over-rated what carried over to the benchmark.
# sixpack eval configs/eval_val.yaml [tracker.*=...]
run:
  name: eval_val
sequences:
  root: datasets/val_sequences_10
  split: val
  seed: 1275
  scenes: 10
  frames: 300
  instances:
    val: 10
models:
  bottle: models/pretrained/bottle_cut/weights.safetensors
  bowl: models/pretrained/bowl_motion180/weights.safetensors
  camera: models/pretrained/camera_motion180/weights.safetensors
  can: models/pretrained/can_motion180/weights.safetensors
  laptop: models/pretrained/laptop_cut/weights.safetensors
  mug: models/pretrained/mug_cut/weights.safetensors
methods:
  icp: false
  no_anchor: false
  ours_centre_anchor: false
robustness:
  seeds: 0
  drop_fraction: 0
report:
  sample_frames: 0
tracker:
  # The bottle's search cube keeps the reference's axes (why: configs/eval_pretrained.yaml).
  cube_turn:
    bottle: 0
