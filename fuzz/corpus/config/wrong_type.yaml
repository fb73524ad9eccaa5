train:
  steps: 3.0
  augment: yes please
