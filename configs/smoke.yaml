# Seconds-long training for tests: a narrow network on tiny renders.
seed: 7
run:
  name: smoke
data:
  category: mug
  instances:
    train: 2
    val: 1
    test: 1
  workers: 1
  image:
    width: 160
    height: 120
frame:
  num_points: 64
  anchor_grid: 3
  crop_size: 16
model:
  num_keypoints: 4
  width_divisor: 8
optim:
  lr: 3.0e-3
  accumulate: 2
schedule:
  steps: 20
  log_every: 2
  val_every: 10
  val_pairs: 2
  checkpoint_every: 4
