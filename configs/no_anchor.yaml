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
  lr: 2.0e-4
schedule:
  steps: 2500
  log_every: 20
  val_every: 250
  checkpoint_every: 100
