train:
  steps: 20
  lr: 1e-4
  augment: false
data:
  split: val
  root: "/tmp/x"
model:
  scale: [1, 2.5, 3]
  any: []
seed: 7
