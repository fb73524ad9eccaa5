seed: 1  # master seed: instances, pairs, weights, order
run:
  name: "mug_bank"  # run directory name under run.root
  root: "runs"  # folder holding run directories
data:
  category: "mug"  # category trained
  instances:
    train: 200  # procedural training instances
    val: 8  # held-out validation instances
    test: 2  # held-out test instances (eval sequences)
  manifest: ""  # instance manifest JSON (e.g. ShapeNet OBJs); empty: procedural instances
  instance_seed: 1  # master seed of the procedural instances
  dataset: ""  # pairs folder from `sixpack data make` (same config and seed); empty: render live
  bank: "datasets/bank_mug_sl"  # frame bank from `sixpack data bank` to form pairs from (two views of one instance); empty: pairs rendered live
  workers: 1  # pair-rendering threads (0: render on the training thread)
  queue: 16  # pairs buffered ahead of the trainer
  image:
    width: 640  # rendered image width (NOCS camera scaled)
    height: 480  # rendered image height
  depth_noise: true  # depth-sensor noise model on training frames
  sensor: "structured_light"  # the depth-sensor model when data.depth_noise is on: clean (mild), structured_light (Kinect v1, Structure Sensor) or active_stereo (RealSense D4xx)
  point_noise: 0.003  # Gaussian point noise, metres
  motion:
    max_angle_deg: 18.0  # relative motion: Euler U(+-a) per axis
    max_translation: 0.05  # relative motion: U(+-t) per axis, m
  still_probability: 0.0  # share of still pairs: the same view twice, only the search cube placed anew (the keypoints must not follow the cube)
  background_swap: 0.0  # bank pairs: share of frames whose background (colour and depth) is swapped for another view's, at the instance's mean depth (the released loader: 0.85)
  max_view_change_deg: 180.0  # bank pairs: the second view's line of sight at most this far from the first's, in the object's frame (180: any two views, as the released loader)
  prior_jitter: 0.02  # prior = GT + U(+-j) per axis, metres
  prior_rotation_deg: 18.0  # prior turned by Euler U(+-a) per axis
  look_jitter: 0.04  # camera's look-at point: the target's centre + U(+-j) per axis, metres (larger: the target off the image centre and cut by its border, as in the sequences)
bank:
  views: 50  # views rendered per instance into a frame bank
  max_prior_jitter: 0.05  # largest data.prior_jitter a bank's crops leave room for, metres
  max_cube_factor: 1.3  # largest frame.cube_factor a bank's crops leave room for
  seed: 1  # seed of a bank's scenes and viewpoints
frame:
  num_points: 500  # M: points sampled in the search cube
  min_points: 50  # fewer observed points: no object here
  anchor_grid: 5  # G: G^3 anchors (1: the no-anchor ablation)
  crop_size: 64  # S: RGB crop size, a multiple of 4
  cube_factor: 1.3  # search cube side / longest box side
  cube_axes: "prior"  # the search cube's axes: the prior's (the paper), or the camera's (only the cube's centre follows the prior)
model:
  num_keypoints: 32  # K
  rgb_features: 32  # per-pixel colour feature size
  recentred_pooling: false  # released code's re-centred pooling (ablation)
  width_divisor: 1  # divides hidden widths (tests only)
  colour_slope: 0.0  # negative slope of the colour path's activations (0: ReLU, whose layers can die)
  colour: true  # the colour path (RGB encoder, fusion col1); false: geometry only (see `sixpack cut-colour`)
  init: ""  # weights (.safetensors) a new run starts from, e.g. to train a model longer; a model with colour may start a model.colour=false run, without its colour path (empty: random weights from seed)
loss:
  anc: 4.0  # weight of the anchor loss (1/N mean, cube units)
  mvc: 3.0  # weight of the multi-view consistency loss
  cen: 1.0  # weight of the centroid loss
  rot: 2.0  # weight of the rotation loss
  sil: 3.0  # weight of the silhouette loss
  sep: 1.0  # weight of the separation loss
  tra: 1.0  # weight of the translation loss
  units: "cube"  # metric terms in the total: in search-cube half sides, or in metres
  theta_scale: 0.01  # scale of rho's angle (symmetric classes)
optim:
  name: "adam"  # optimiser
  lr: 0.001  # learning rate
  schedule: "cosine"  # learning rate over the run: constant, or a cosine from optim.lr to optim.lr_min
  lr_min: 5e-05  # learning rate at the last step of a cosine schedule
  momentum: 0.9  # SGD momentum
  weight_decay: 0.0  # L2 weight decay
  accumulate: 2  # pairs whose gradients make one step
  replicas: 1  # copies of the network a step's pairs are split over, each on its own thread, their gradients summed in copy order (the numbers depend on this, not on the threads)
  clip_norm: 10.0  # gradient-norm clip (0: off)
schedule:
  steps: 75000  # optimiser steps
  log_every: 50  # steps between metrics.jsonl lines
  val_every: 2500  # steps between validations
  val_pairs: 64  # validation pairs (fixed, val instances)
  val_seed: 0  # seed of the validation pairs, so runs of other seeds are scored on the same pairs (0: the master seed)
  checkpoint_every: 500  # steps between checkpoints
  keep_checkpoints: 3  # step checkpoints kept
