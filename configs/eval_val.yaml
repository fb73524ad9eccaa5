# Validation sequences for tuning the tracker: val-split instances in other scenes (seed 1275),
# so tracker settings are chosen without looking at the benchmark's test sequences.
# sixpack eval configs/eval_val.yaml [tracker.*=...]
run:
  name: eval_val
sequences:
  root: datasets/val_sequences
  split: val
  seed: 1275
  scenes: 4
  frames: 300
models:
  bottle: models/pretrained/bottle/weights.safetensors
  bowl: models/pretrained/bowl/weights.safetensors
  camera: models/pretrained/camera/weights.safetensors
  can: models/pretrained/can/weights.safetensors
  laptop: models/pretrained/laptop/weights.safetensors
  mug: models/pretrained/mug/weights.safetensors
methods:
  icp: false
  no_anchor: false
  ours_centre_anchor: false
robustness:
  seeds: 0
  drop_fraction: 0
report:
  sample_frames: 0
