trian:
  steps: 3
