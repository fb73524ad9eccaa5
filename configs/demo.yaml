# A mug model in about seven minutes on a 2-core laptop-class CPU (README command one).
# Smaller than the paper: fewer instances and steps, 320x240 renders, lr raised for the short run.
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
  lr: 3.0e-4
  accumulate: 4
schedule:
  steps: 1500
  log_every: 10
  val_every: 100
  val_pairs: 16
  checkpoint_every: 100
