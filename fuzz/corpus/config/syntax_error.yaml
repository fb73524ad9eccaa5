train: [1, 2
