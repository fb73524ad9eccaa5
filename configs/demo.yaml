# A mug model in about seven minutes on a 2-core laptop-class CPU (README command one).
# Smaller than the per-category configs: fewer instances and steps, same recipe otherwise.
seed: 1
run:
  name: demo
data:
  category: mug
  instances:
    train: 8
    val: 2
    test: 2
  workers: 1
  image:
    width: 320
    height: 240
optim:
  lr: 1.0e-3
  accumulate: 2
  schedule: cosine
  lr_min: 5.0e-5
loss:
  rot: 2
schedule:
  steps: 3000
  log_every: 25
  val_every: 250
  val_pairs: 16
  checkpoint_every: 250
