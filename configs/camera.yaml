# Full per-category training of 6-PACK for 'camera': the released code's pairs, sizes and loss
# weights (metric terms in search-cube units); 320x240 renders, Adam at 1e-3 with a cosine decay
# over 8k steps of 2 pairs, so it fits about 15 minutes on one core of a 2-core machine.
# sixpack train configs/camera.yaml     (renders pairs live with one worker thread), or from a folder:
# sixpack data make configs/camera.yaml --out datasets/pairs_camera --pairs 8000 data.workers=2
# sixpack train configs/camera.yaml data.dataset=datasets/pairs_camera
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
  image:
    width: 320
    height: 240
model:
  # 32 keypoints, not the released code's 8: from random weights 32 tracked the camera better on
  # the validation sequences than 8 or 16 (docs/experiments.md, "Keypoints per set").
  num_keypoints: 32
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
  val_pairs: 32
  checkpoint_every: 500
