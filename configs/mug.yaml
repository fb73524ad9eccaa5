# Full per-category training of 6-PACK for 'mug': the released code's pairs, sizes and
# accumulation; 320x240 renders and 2.5k steps at lr 2e-4 so it fits ~25 min on 2 cores.
# sixpack train configs/mug.yaml
seed: 1
run:
  name: mug
data:
  category: mug
  instances:
    train: 24
    val: 2
    test: 2
  workers: 1
  image:
    width: 320
    height: 240
optim:
  lr: 2.0e-4
  accumulate: 8
schedule:
  steps: 2500
  log_every: 20
  val_every: 250
  val_pairs: 32
  checkpoint_every: 100
