# 6-PACK for 'camera' from a frame bank: pairs of two independent views of one instance, as the
# released loader forms them (200 training instances x 50 views at 640x480), each frame's search
# cube perturbed by Euler U(+-18 deg) and U(+-2 cm), 3 mm point noise; depth through the
# structured-light sensor model (the REAL275 camera's family); the loss weights and network of
# configs/camera.yaml. The released loader's U(+-5 cm) and 85 % background swap are off: from
# random weights neither learned rotation at this budget (docs/experiments.md, 2026-12-22). Hours
# of CPU: a killed training continues with --resume.
#   sixpack data bank configs/camera_bank.yaml --out datasets/bank_camera_sl
#   sixpack train configs/camera_bank.yaml
seed: 1
run:
  name: camera_bank
data:
  category: camera
  bank: datasets/bank_camera_sl
  sensor: structured_light
  instances:
    train: 200
    val: 8
    test: 2
  workers: 1
  image:
    width: 640
    height: 480
  prior_jitter: 0.02
  prior_rotation_deg: 18
  background_swap: 0
bank:
  views: 50
model:
  num_keypoints: 32
optim:
  lr: 1.0e-3
  accumulate: 2
  schedule: cosine
  lr_min: 5.0e-5
loss:
  rot: 2
schedule:
  steps: 75000
  log_every: 50
  val_every: 2500
  val_pairs: 64
  checkpoint_every: 500
