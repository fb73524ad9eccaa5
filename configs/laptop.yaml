# Full per-category training of 6-PACK for 'laptop' (the paper's released-code settings).
# sixpack train configs/laptop.yaml
seed: 1
run:
  name: laptop
data:
  category: laptop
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
