# The default benchmark: 6 scenes x 300 frames at 640x480 (like NOCS REAL275's six test videos),
# every category whose model is given.
# sixpack eval configs/eval.yaml models.mug=runs/mug no_anchor.mug=runs/mug_noanchor ...
run:
  name: eval
sequences:
  root: datasets/sequences
  scenes: 6
  frames: 300
tracker:
  # The bottle's search cube keeps the reference's axes (why: configs/eval_pretrained.yaml).
  cube_turn:
    bottle: 0
