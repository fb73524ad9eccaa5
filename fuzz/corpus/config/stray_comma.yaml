{seed: 1},
