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
  # The bottle's search cube keeps the reference keypoints' axes until they are renewed: on the
  # two ten-scene validation sets ours' 5°5cm for the bottle rose 11.6 points [+2.4, +23.0]
  # (20 tracks); the other categories did not gain (docs/architecture.md, "search cube's axes").
  cube_turn:
    bottle: 0
