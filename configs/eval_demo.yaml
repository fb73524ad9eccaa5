# The demo's short held-out evaluation: 2 scenes x 60 frames at 320x240, mug only.
# Pass the model: sixpack eval configs/eval_demo.yaml models.mug=runs/demo
run:
  name: demo_eval
sequences:
  root: datasets/sequences_demo
  scenes: 2
  frames: 60
  width: 320
  height: 240
robustness:
  seeds: 2
