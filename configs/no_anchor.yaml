# The no-anchor ablation (KeypointNet-like): one anchor at the cube centre, keypoints from one
# pooled feature. Same schedule as the per-category configs; pick the category on the command line:
# sixpack train configs/no_anchor.yaml data.category=mug run.name=mug_noanchor
seed: 1
run:
  name: no_anchor
data:
  category: mug
  instances:
    train: 24
  workers: 1
  image:
    width: 320
    height: 240
frame:
  anchor_grid: 1
optim:
  lr: 1.0e-3
  accumulate: 2
  schedule: cosine
  lr_min: 5.0e-5
loss:
  rot: 2
schedule:
  steps: 8000
  log_every: 50
  val_every: 1000
  checkpoint_every: 500
