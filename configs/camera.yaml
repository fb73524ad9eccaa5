# Full per-category training of 6-PACK for 'camera' (the paper's released-code settings).
# sixpack train configs/camera.yaml
seed: 1
run:
  name: camera
data:
  category: camera
  instances:
    train: 24
    val: 2
    test: 2
  workers: 1
optim:
  lr: 1.0e-4
  accumulate: 8
schedule:
  steps: 3000
  log_every: 20
  val_every: 250
  val_pairs: 32
  checkpoint_every: 100
